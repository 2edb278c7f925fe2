#include "detector/frame.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace storm::detector {

Pose PoseTrack::at(double t) const {
  if (poses.empty()) return Pose::Identity();
  if (poses.size() == 1 || dt <= 0) return poses.front();
  const double u = std::clamp((t - t0) / dt, 0.0, static_cast<double>(poses.size() - 1));
  const size_t j = std::min(static_cast<size_t>(u), poses.size() - 2);
  const double w = u - static_cast<double>(j);
  const Eigen::Quaterniond qa(poses[j].linear()), qb(poses[j + 1].linear());
  Pose p = Pose::Identity();
  p.linear() = qa.slerp(w, qb).toRotationMatrix();
  p.translation() = (1 - w) * poses[j].translation() + w * poses[j + 1].translation();
  return p;
}

namespace {
bool rigid(const Pose& T) {
  return T.matrix().allFinite() &&
         (T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         T.linear().determinant() > 0;
}
}  // namespace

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
