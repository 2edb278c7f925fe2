#pragma once
// voxblox's projective TSDF integrator as Dynablox runs it (voxblox branch dynablox/release,
// projective_tsdf_integrator_inl.h; kAdaptive interpolation, voxel carving on): each scan becomes
// a range image (the nearest return per pixel), every block that a ray from the sensor to 0.4 m
// behind its point crosses is allocated, and every voxel of those blocks is projected into the
// image and gets a TSDF update from the interpolated range there.
#include <cstdint>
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
  // Where a voxel projects into the image, for a given sensor pose: the pixel above and left of
  // it, the fractions towards the next ones, its distance and its observation weight.
  struct Projection {
    int16_t h = -1, w = -1;  // -1: not in the image, or out of the rays' length
    float dh = 0, dw = 0, distance = 0, weight = 0;
  };
  [[nodiscard]] Projection project(const Eigen::Vector3f& t_C_voxel) const;
  [[nodiscard]] float interpolate(const Projection& p) const;  // kAdaptive
  void update_voxel(const Projection& p, TsdfVoxel& voxel) const;
  TsdfConfig config_;
  TsdfLayer& layer_;
  int rows_, cols_;
  float fov_rad_, trunc_, min_ray_, max_ray_, max_weight_, rays_per_distance_squared_;
  std::vector<float> image_;
  std::vector<Eigen::Vector3i> touched_;
  // The projections of every voxel of each block (by serial) for the pose of the last scan: a
  // sensor that did not move reuses them (the trigonometry is most of the integration's time).
  Eigen::Matrix4f cached_pose_ = Eigen::Matrix4f::Zero();
  std::vector<std::vector<Projection>> cache_;
};

}  // namespace storm::detector::dynablox
