#pragma once
// detectionCB's depth branch (dynamicDetector::dbscanDetect and uvDetect): the depth image's
// points (every depth_skip_pixel-th pixel inside the margin), one per 0.1 m voxel that holds
// voxel_occupied_thresh of them, in the height band, clustered by DBSCAN; and the UV detector's
// boxes. Both in the world frame.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "detector/lvdot/config.hpp"
#include "detector/lvdot/types.hpp"

namespace storm::detector::lvdot {

/// A 16-bit depth image as the camera driver gives it, with its intrinsics.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<uint16_t> data;  // row-major, depth_scale_factor units per metre; 0: no depth
  double fx = 0, fy = 0, cx = 0, cy = 0;
  [[nodiscard]] bool empty() const { return data.empty(); }
};

struct DepthOutput {
  Detections db;        // DBSCAN boxes (the middle of the points' extent, at least 0.1 m wide in x and y)
  std::vector<Box> uv;  // the UV detector's, moved into the world
};

class DepthDetector {
 public:
  /// One tick's depth branch. `camera`: the depth camera's pose (optical frame) when the image
  /// was taken; `robot`: the body position the +-5 m voxel window is centred on. An empty image
  /// gives no DBSCAN boxes and leaves the UV boxes as they were (the original skips the UV
  /// detector then).
  void detect(const DepthImage& image, const SensorPose& camera, const Eigen::Vector3d& robot, const Config& config);
  [[nodiscard]] const DepthOutput& output() const { return out_; }

 private:
  void project(const DepthImage& image, const SensorPose& camera, const Config& config);
  Points voxel_filter(const Eigen::Vector3d& robot, const Config& config);
  DepthOutput out_;
  std::vector<int> count_;       // points per voxel of the +-5 m window, zero between calls
  std::vector<int64_t> touched_;  // the voxels counted in this call
  Points proj_;
  std::vector<double> depths_;
};

}  // namespace storm::detector::lvdot
