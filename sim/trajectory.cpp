#include "sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/rng.hpp"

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

namespace {
double wrap_angle(double a) { return std::remainder(a, 2.0 * M_PI); }
}  // namespace

FlightPlanTrajectory::FlightPlanTrajectory(FlightPlan plan, double t_begin, double t_end, std::string name)
    : Trajectory(std::move(name), t_begin, t_end), plan_(std::move(plan)) {
  const auto bad = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("trajectory '{}': {}", this->name(), what));
  };
  if (plan_.points.empty()) bad("a flight plan needs at least its start point");
  if (!(plan_.speed > 0 && plan_.speed <= 20)) bad(fmt::format("speed {} m/s, allowed (0, 20]", plan_.speed));
  if (!(plan_.max_accel > 0 && plan_.max_accel <= 20))
    bad(fmt::format("max_accel {} m/s^2, allowed (0, 20]", plan_.max_accel));
  if (!(plan_.yaw_rate >= 0 && plan_.yaw_rate <= 10)) bad(fmt::format("yaw_rate {} rad/s, allowed 0 .. 10", plan_.yaw_rate));
  if (!(plan_.hover >= 0 && plan_.hover <= 1)) bad(fmt::format("hover {} m, allowed 0 .. 1", plan_.hover));
  if (!std::isfinite(t_begin)) bad("start time must be finite");
  std::vector<Vec3> pts = plan_.points;
  if (plan_.loop && pts.size() > 1) pts.push_back(pts.front());
  double t = 0, yaw = plan_.yaw0;
  for (size_t i = 1; i < pts.size(); ++i) {
    const Vec3 d = pts[i] - pts[i - 1];
    const double len = d.norm();
    if (!(len > 1e-9)) bad(fmt::format("waypoints {} and {} coincide", i - 1, i % plan_.points.size()));
    if (plan_.heading == FlightPlan::Heading::path && d.head<2>().norm() > 1e-9) {
      const double want = std::atan2(d.y(), d.x());
      const double turn = std::abs(wrap_angle(want - yaw));
      if (turn > 1e-9) {
        if (!(plan_.yaw_rate > 0)) bad("heading path needs yaw_rate > 0 to turn at the waypoints");
        segs_.push_back({pts[i - 1], pts[i - 1], yaw, yaw + wrap_angle(want - yaw), t, turn / plan_.yaw_rate, 0, 0});
        t += segs_.back().dur;
        times_.push_back(t);
        yaw = want;
      }
    }
    // Raised-cosine ramps: v(s) = V (1 - cos(pi s / T)) / 2 over T = pi V / (2 a_max), each ramp
    // covering V T / 2; a leg too short to reach the cruise speed flies at a lower peak.
    double v = plan_.speed, ramp = M_PI * v / (2 * plan_.max_accel);
    if (v * ramp > len) {
      v = std::sqrt(2 * plan_.max_accel * len / M_PI);
      ramp = M_PI * v / (2 * plan_.max_accel);
    }
    const double cruise = (len - v * ramp) / v;
    segs_.push_back({pts[i - 1], pts[i], yaw, yaw, t, 2 * ramp + cruise, v, ramp});
    t += segs_.back().dur;
    times_.push_back(t);
  }
  // Position hold: each axis a sum of sinusoids, 0.05-1.5 Hz log-spaced, amplitudes of a
  // first-order low-pass at 0.3 Hz (the position loop's bandwidth filtering white disturbance),
  // random phases, scaled to the RMS asked (horizontal; vertical half; yaw 0.6 deg per 5 cm).
  constexpr int kWaves = 8;
  Rng rng(plan_.seed, 0xF11917ULL);
  const double rms[4] = {plan_.hover, plan_.hover, 0.5 * plan_.hover, plan_.hover / 0.05 * 0.6 * M_PI / 180};
  for (int axis = 0; axis < 4; ++axis) {
    double power = 0;
    for (int k = 0; k < kWaves; ++k) {
      const double f = 0.05 * std::pow(30.0, k / (kWaves - 1.0)) * (1 + 0.1 * rng.uniform());
      const double a = 1.0 / std::sqrt(1 + (f / 0.3) * (f / 0.3));
      waves_[axis].push_back({a, f, 2 * M_PI * rng.uniform()});
      power += 0.5 * a * a;
    }
    for (auto& w : waves_[axis]) w.amp *= power > 0 ? rms[axis] / std::sqrt(power) : 0;
  }
}

void FlightPlanTrajectory::state(double u, Vec3& p, Vec3& acc, double& yaw) const {
  acc = Vec3::Zero();
  if (segs_.empty()) {
    p = plan_.points.front();
    yaw = plan_.yaw0;
    return;
  }
  const double total = times_.back();
  if (plan_.loop) u = std::fmod(std::max(0.0, u), total);
  if (u >= total) {
    p = segs_.back().b;
    yaw = segs_.back().yaw_b;
    return;
  }
  const size_t i = std::min<size_t>(
      static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), u) - times_.begin()), segs_.size() - 1);
  const Seg& g = segs_[i];
  const double s = std::clamp(u - g.t0, 0.0, g.dur);
  if (g.v == 0) {  // a turn in place
    p = g.a;
    yaw = g.yaw_a + (g.yaw_b - g.yaw_a) * (g.dur > 0 ? s / g.dur : 1.0);
    return;
  }
  yaw = g.yaw_a;
  const Vec3 dir = (g.b - g.a).normalized();
  const double T = g.ramp, V = g.v, w = M_PI / T;
  double dist = 0, a = 0;
  if (s < T) {
    dist = V / 2 * (s - std::sin(w * s) / w);
    a = V / 2 * w * std::sin(w * s);
  } else if (s < g.dur - T) {
    dist = V * T / 2 + V * (s - T);
  } else {
    const double r = g.dur - s;  // time left: the mirror of the first ramp
    dist = (g.b - g.a).norm() - V / 2 * (r - std::sin(w * r) / w);
    a = -V / 2 * w * std::sin(w * r);
  }
  p = g.a + dist * dir;
  acc = a * dir;
}

Pose FlightPlanTrajectory::pose_unchecked(double t) const {
  const double u = t - t_begin();
  Vec3 p, acc;
  double yaw;
  state(u, p, acc, yaw);
  if (plan_.heading == FlightPlan::Heading::spin) yaw = plan_.yaw0 + plan_.yaw_rate * u;
  for (int axis = 0; axis < 4; ++axis)
    for (const auto& w : waves_[axis]) {
      const double ph = 2 * M_PI * w.freq * u + w.phase;
      if (axis < 3) {
        p[axis] += w.amp * std::sin(ph);
        acc[axis] -= w.amp * std::pow(2 * M_PI * w.freq, 2) * std::sin(ph);
      } else {
        yaw += w.amp * std::sin(ph);
      }
    }
  Pose out = Pose::Identity();
  out.translation() = p;
  const Vec3 xc(std::cos(yaw), std::sin(yaw), 0);
  if (!plan_.tilt) {
    out.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    return out;
  }
  const Vec3 zb = (acc + Vec3(0, 0, 9.81)).normalized();
  const Vec3 yb = zb.cross(xc).normalized();
  out.linear().col(0) = yb.cross(zb);
  out.linear().col(1) = yb;
  out.linear().col(2) = zb;
  return out;
}

FunctionTrajectory::FunctionTrajectory(std::function<Pose(double)> f, double t_begin, double t_end,
                                       std::string name)
    : Trajectory(std::move(name), t_begin, t_end), f_(std::move(f)) {}

}  // namespace storm::sim
