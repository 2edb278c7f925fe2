#pragma once
// A sensor's pose over one scan, sampled uniformly: what the simulator writes and what a detector
// de-skews with. One type for both, so the interpolation is written once.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace storm::common {

using Pose = Eigen::Isometry3d;

/// T_world_sensor sampled uniformly: poses[k] at t0 + k * dt.
struct PoseTrack {
  double t0 = 0, dt = 0;  // absolute time of the first sample, spacing
  std::vector<Pose> poses;
  /// Pose at absolute time t: linear in translation, slerp in rotation, clamped to the track;
  /// identity for an empty track.
  [[nodiscard]] Pose at(double t) const;
};

}  // namespace storm::common
