#include "sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::sim {

Trajectory::Trajectory(std::string name, double t_begin, double t_end)
    : name_(std::move(name)), t_begin_(t_begin), t_end_(t_end) {
  if (std::isnan(t_begin) || std::isnan(t_end) || !(t_begin <= t_end))
    throw std::invalid_argument(
        fmt::format("trajectory '{}': interval [{}, {}] s is empty or NaN", name_, t_begin, t_end));
}

void Trajectory::check_time(double t) const {
  if (!(t >= t_begin_ && t <= t_end_))
    throw std::out_of_range(fmt::format("trajectory '{}': time {} s is outside its interval [{}, {}] s",
                                        name_, t, t_begin_, t_end_));
}

namespace {
constexpr double kDiffStep = 1e-4;  // s; velocities by central differences
std::pair<double, double> diff_interval(const Trajectory& tr, double t) {
  tr.check_time(t);
  const double a = std::max(tr.t_begin(), t - kDiffStep);
  const double b = std::min(tr.t_end(), t + kDiffStep);
  return {a, b};
}
}  // namespace

Vec3 Trajectory::linear_velocity(double t) const {
  const auto [a, b] = diff_interval(*this, t);
  if (b <= a) return Vec3::Zero();
  return (pose_unchecked(b).translation() - pose_unchecked(a).translation()) / (b - a);
}

Vec3 Trajectory::angular_velocity(double t) const {
  const auto [a, b] = diff_interval(*this, t);
  if (b <= a) return Vec3::Zero();
  const Eigen::Matrix3d dR = pose_unchecked(b).linear() * pose_unchecked(a).linear().transpose();
  const Eigen::AngleAxisd aa(dR);
  return aa.axis() * aa.angle() / (b - a);
}

StaticTrajectory::StaticTrajectory(const Pose& pose, std::string name, double t_begin, double t_end)
    : Trajectory(std::move(name), t_begin, t_end), pose_(pose) {}

ConstantVelocityTrajectory::ConstantVelocityTrajectory(const Pose& start, const Vec3& velocity,
                                                       double t_begin, double t_end, std::string name)
    : Trajectory(std::move(name), t_begin, t_end), start_(start), velocity_(velocity) {
  if (!std::isfinite(t_begin) || !velocity.allFinite())
    throw std::invalid_argument(
        fmt::format("trajectory '{}': start time and velocity must be finite", this->name()));
}

Pose ConstantVelocityTrajectory::pose_unchecked(double t) const {
  Pose p = start_;
  p.translation() += velocity_ * (t - t_begin());
  return p;
}

HoverTrajectory::HoverTrajectory(const Pose& centre, double amplitude, double t_begin, double t_end,
                                 std::string name)
    : Trajectory(std::move(name), t_begin, t_end), centre_(centre), amplitude_(amplitude) {
  if (!(amplitude >= 0 && amplitude <= 1.0))
    throw std::invalid_argument(
        fmt::format("trajectory '{}': hover amplitude {} m, allowed 0..1 m", this->name(), amplitude));
}

Pose HoverTrajectory::pose_unchecked(double t) const {
  const double w = 2.0 * M_PI;
  const Vec3 d(std::sin(w * 0.31 * t), std::sin(w * 0.23 * t + 1.0), 0.5 * std::sin(w * 0.17 * t + 2.0));
  Pose p = centre_;
  p.translation() += amplitude_ * d;
  p.linear() = Eigen::AngleAxisd(amplitude_ * 0.5 * std::sin(w * 0.11 * t), Vec3::UnitZ()) * centre_.linear();
  return p;
}

WaypointTrajectory::WaypointTrajectory(std::vector<Vec3> points, double speed, bool loop, double t_begin,
                                       double t_end, std::string name, bool face_travel)
    : Trajectory(std::move(name), t_begin, t_end),
      points_(std::move(points)),
      speed_(speed),
      loop_(loop),
      face_travel_(face_travel) {
  if (points_.size() < 2)
    throw std::invalid_argument(
        fmt::format("trajectory '{}': needs at least 2 waypoints, got {}", this->name(), points_.size()));
  if (!(speed > 0 && speed < 50))
    throw std::invalid_argument(
        fmt::format("trajectory '{}': speed {} m/s, allowed (0, 50)", this->name(), speed));
  if (!std::isfinite(t_begin))
    throw std::invalid_argument(fmt::format("trajectory '{}': start time must be finite", this->name()));
  if (loop_) points_.push_back(points_.front());
  arc_.push_back(0.0);
  for (size_t i = 1; i < points_.size(); ++i) {
    const double len = (points_[i] - points_[i - 1]).norm();
    if (!(len > 1e-9))
      throw std::invalid_argument(fmt::format("trajectory '{}': waypoints {} and {} coincide", this->name(),
                                              i - 1, i % (points_.size() - loop_)));
    arc_.push_back(arc_.back() + len);
  }
}

Pose WaypointTrajectory::pose_unchecked(double t) const {
  double s = speed_ * (t - t_begin());
  const double total = arc_.back();
  s = loop_ ? std::fmod(s, total) : std::min(s, total);
  const size_t i = std::min<size_t>(
      static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()), arc_.size() - 1);
  const Vec3 a = points_[i - 1], b = points_[i];
  const double u = (s - arc_[i - 1]) / (arc_[i] - arc_[i - 1]);
  const Vec3 d = b - a;
  return make_pose(a + u * d, 0, 0, face_travel_ ? std::atan2(d.y(), d.x()) : 0.0);
}

FunctionTrajectory::FunctionTrajectory(std::function<Pose(double)> f, double t_begin, double t_end,
                                       std::string name)
    : Trajectory(std::move(name), t_begin, t_end), f_(std::move(f)) {}

}  // namespace storm::sim
