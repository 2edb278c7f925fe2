#pragma once
// voxblox's projective TSDF integrator as Dynablox runs it (voxblox branch dynablox/release,
// projective_tsdf_integrator_inl.h; kAdaptive interpolation, voxel carving on): each scan becomes
// a range image (the nearest return per pixel), every block that a ray from the sensor to 0.4 m
// behind its point crosses is allocated, and every voxel of those blocks is projected into the
// image and gets a TSDF update from the interpolated range there.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "detector/dynablox/config.hpp"
#include "detector/dynablox/tsdf_layer.hpp"

namespace storm::detector::dynablox {

class ProjectiveIntegrator {
 public:
  ProjectiveIntegrator(const TsdfConfig& config, TsdfLayer& layer);
  /// One scan: `points_C` in the sensor frame, `T_G_C` the sensor's pose. Blocks it updates are
  /// flagged `updated` for the ever-free pass.
  void integrate(const Eigen::Isometry3f& T_G_C, const std::vector<Eigen::Vector3f>& points_C);

  /// The range image of the last scan (row-major, rows top to bottom), for tests.
  [[nodiscard]] const std::vector<float>& range_image() const { return image_; }
  /// The pixel (row h, column w) of a bearing, as voxblox computes it; false outside the image.
  /// Integer pixels truncate (points are binned so), float ones do not (voxels are looked up so).
  bool bearing_to_image(const Eigen::Vector3f& bearing, int& h, int& w) const;
  bool bearing_to_image(const Eigen::Vector3f& bearing, float& h, float& w) const;

 private:
  [[nodiscard]] float pixel(int h, int w) const {
    return h < rows_ && w < cols_ ? image_[static_cast<size_t>(h) * static_cast<size_t>(cols_) + static_cast<size_t>(w)]
                                  : 0.f;
  }
  [[nodiscard]] float interpolate(float h, float w) const;  // kAdaptive
  void update_voxel(const Eigen::Vector3f& t_C_voxel, TsdfVoxel& voxel) const;
  TsdfConfig config_;
  TsdfLayer& layer_;
  int rows_, cols_;
  float fov_rad_, trunc_, min_ray_, max_ray_, max_weight_, rays_per_distance_squared_;
  std::vector<float> image_;
  std::vector<Eigen::Vector3i> touched_;
};

}  // namespace storm::detector::dynablox
