#include "common/pose_track.hpp"

#include <algorithm>

namespace storm::common {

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

}  // namespace storm::common
