#include "detector/frame.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace storm::detector {

namespace {
bool rigid(const Pose& T) {
  return T.matrix().allFinite() &&
         (T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         T.linear().determinant() > 0;
}
}  // namespace

bool track_moves(const PoseTrack& track) {
  bool moves = false;
  for (const auto& P : track.poses) moves |= !P.isApprox(track.poses.front(), 1e-12);
  return moves;
}

const Pose& pose_at_point(const Frame& frame, const FramePoint& p) {
  const auto& track = frame.sensor_poses;
  const double u = std::round((frame.t_start + p.t - track.t0) / track.dt);
  return track.poses[std::min(track.poses.size() - 1, static_cast<size_t>(std::max(0.0, u)))];
}

void deskew(const Frame& frame, std::vector<Vec3>& world, std::vector<Vec3>* origin) {
  const size_t n = frame.points.size();
  world.resize(n);
  if (origin) origin->resize(n);
  const auto& track = frame.sensor_poses;
  const bool moves = track_moves(track) && track.dt > 0;
  for (size_t i = 0; i < n; ++i) {
    const FramePoint& p = frame.points[i];
    const Pose& T = !moves ? (track.poses.empty() ? frame.T_world_sensor : track.poses.front())
                           : pose_at_point(frame, p);
    world[i] = T * Vec3(p.x, p.y, p.z);
    if (origin) (*origin)[i] = T.translation();
  }
}

std::string frame_problem(const Frame& f, double last_stamp) {
  if (!std::isfinite(f.stamp) || !std::isfinite(f.t_start))
    return fmt::format("frame stamp {} or start {} is not finite", f.stamp, f.t_start);
  if (!(f.stamp > last_stamp))
    return fmt::format("frame stamp {:.6f} s is not after the previous frame's {:.6f} s", f.stamp,
                       last_stamp);
  if (!rigid(f.T_world_sensor))
    return fmt::format("frame at {:.6f} s: T_world_sensor is not a rigid transform", f.stamp);
  for (const auto& T : f.sensor_poses.poses)
    if (!rigid(T))
      return fmt::format("frame at {:.6f} s: a pose of its track is not a rigid transform", f.stamp);
  return {};
}

}  // namespace storm::detector
