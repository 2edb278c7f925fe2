#include "scenarios/quadcopter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::scenarios {

using sim::Vec3;

Vec3 FlightPath::position(double t) const {
  const double u = std::clamp((t - t0) / dt, 0.0, static_cast<double>(p.size() - 1));
  const size_t i = std::min(static_cast<size_t>(u), p.size() - 1);
  if (i + 1 >= p.size()) return p.back();
  const double w = u - static_cast<double>(i);
  return (1 - w) * p[i] + w * p[i + 1];
}

Vec3 FlightPath::velocity(double t) const { return (position(t + dt) - position(t - dt)) / (2 * dt); }

Vec3 FlightPath::acceleration(double t) const {
  const double h = 5 * dt;  // smooths the piecewise-linear samples
  return (position(t + h) - 2 * position(t) + position(t - h)) / (h * h);
}

namespace {

// Centripetal Catmull-Rom segment between p1 and p2.
Vec3 catmull_rom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double u) {
  auto knot = [](double t, const Vec3& a, const Vec3& b) {
    return t + std::sqrt(std::max((b - a).norm(), 1e-6));
  };
  const double t0 = 0, t1 = knot(t0, p0, p1), t2 = knot(t1, p1, p2), t3 = knot(t2, p2, p3);
  const double t = t1 + u * (t2 - t1);
  const Vec3 a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
  const Vec3 a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
  const Vec3 a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
  const Vec3 b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
  const Vec3 b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
  return (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2;
}

}  // namespace

Vec3 spline_point(const std::vector<Vec3>& wp, size_t i, double u) {
  const Vec3 p0 = i == 0 ? 2 * wp[0] - wp[1] : wp[i - 1];
  const Vec3 p3 = i + 2 < wp.size() ? wp[i + 2] : 2 * wp[i + 1] - wp[i];
  return catmull_rom(p0, wp[i], wp[i + 1], p3, u);
}

FlightPath time_flight(const std::vector<Vec3>& wp, double max_speed, double max_accel, double t0) {
  if (!(max_speed > 0) || !(max_accel > 0) || wp.empty())
    throw std::invalid_argument(fmt::format(
        "flight: max_speed {} and max_accel {} must be > 0, with waypoints", max_speed, max_accel));
  FlightPath f;
  f.t0 = t0;
  if (wp.size() == 1) {
    f.p = {wp.front(), wp.front()};
    return f;
  }
  // Dense curve through the waypoints, resampled every ds of arc length.
  std::vector<Vec3> dense;
  for (size_t i = 0; i + 1 < wp.size(); ++i) {
    const Vec3 p0 = i == 0 ? 2 * wp[0] - wp[1] : wp[i - 1];
    const Vec3 p3 = i + 2 < wp.size() ? wp[i + 2] : 2 * wp[i + 1] - wp[i];
    const int n = std::max(8, static_cast<int>((wp[i + 1] - wp[i]).norm() / 0.005));
    for (int k = 0; k < n; ++k)
      dense.push_back(catmull_rom(p0, wp[i], wp[i + 1], p3, static_cast<double>(k) / n));
  }
  dense.push_back(wp.back());
  constexpr double ds = 0.01;
  std::vector<Vec3> pts{dense.front()};
  double carry = 0;
  for (size_t i = 1; i < dense.size(); ++i) {
    const Vec3 a = dense[i - 1], b = dense[i];
    double seg = (b - a).norm(), at = 0;
    while (carry + seg - at >= ds) {
      at += ds - carry;
      carry = 0;
      pts.push_back(a + (b - a) * (at / seg));
    }
    carry += seg - at;
  }
  if ((pts.back() - wp.back()).norm() > 1e-9) pts.push_back(wp.back());
  // Speed limit per sample: max_speed, and the centripetal limit sqrt(a_lat / curvature).
  const double a_lat = 0.7 * max_accel, a_long = 0.7 * max_accel;
  const size_t n = pts.size();
  std::vector<double> v(n, max_speed);
  // Curvature: the larger of the turns over +-2 cm and +-10 cm (single 1 cm samples are noisy,
  // wide windows miss tight turns).
  auto kappa_at = [&](size_t i, size_t w) {
    const size_t a = i >= w ? i - w : 0, b = std::min(n - 1, i + w);
    const Vec3 d1 = pts[i] - pts[a], d2 = pts[b] - pts[i];
    const double l1 = d1.norm(), l2 = d2.norm();
    if (l1 < 1e-9 || l2 < 1e-9) return 0.0;
    return std::acos(std::clamp(d1.dot(d2) / (l1 * l2), -1.0, 1.0)) / (0.5 * (l1 + l2));
  };
  for (size_t i = 1; i + 1 < n; ++i) {
    const double kappa = std::max(kappa_at(i, 2), kappa_at(i, 10));
    if (kappa > 1e-9) v[i] = std::min(v[i], std::sqrt(a_lat / kappa));
  }
  v.front() = v.back() = 0;
  for (size_t i = 1; i < n; ++i)
    v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2 * a_long * (pts[i] - pts[i - 1]).norm()));
  for (size_t i = n - 1; i-- > 0;)
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * a_long * (pts[i + 1] - pts[i]).norm()));
  // Time of each sample, then positions every dt.
  std::vector<double> t(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    const double vm = 0.5 * (v[i] + v[i - 1]);
    t[i] = t[i - 1] + (pts[i] - pts[i - 1]).norm() / std::max(vm, 1e-3);
  }
  size_t j = 0;
  for (double tt = 0; tt <= t.back() + f.dt; tt += f.dt) {
    while (j + 1 < n && t[j + 1] < tt) ++j;
    if (j + 1 >= n) {
      f.p.push_back(pts.back());
      continue;
    }
    const double w = (tt - t[j]) / std::max(t[j + 1] - t[j], 1e-12);
    f.p.push_back(pts[j] + std::clamp(w, 0.0, 1.0) * (pts[j + 1] - pts[j]));
  }
  return f;
}

double flight_clearance(const FlightPath& f, const std::vector<Obstacle>& obstacles, double vertical,
                        double t_end) {
  double best = std::numeric_limits<double>::infinity();
  const auto last = std::min(f.p.size(), static_cast<size_t>(std::max(0.0, (t_end - f.t0) / f.dt)) + 2);
  for (size_t i = 0; i < last; i += 2)
    for (const auto& o : obstacles)
      if (f.p[i].z() - o.height < vertical) best = std::min(best, distance(o.footprint, f.p[i].head<2>()));
  return best;
}

sim::Body make_quadcopter(const std::string& name, std::shared_ptr<const FlightPath> flight, double t_end) {
  // Frame with its origin at the centre of the bounding box (0.2 m tall: z from -0.1 to 0.1).
  sim::Mesh m;
  m.append(sim::make_box(Vec3(0.20, 0.14, 0.08)), sim::make_pose(Vec3(0, 0, 0.02)));   // plates + battery
  m.append(sim::make_box(Vec3(0.12, 0.10, 0.03)), sim::make_pose(Vec3(0, 0, 0.075)));  // autopilot, GPS
  const double arm = 0.25;  // m, centre to motor: 0.5 m motor to motor
  for (int k = 0; k < 4; ++k) {
    const double a = M_PI / 4 + k * M_PI / 2;
    const Vec3 motor(arm * std::cos(a), arm * std::sin(a), 0.03);
    m.append(sim::make_box(Vec3(arm, 0.03, 0.03)), sim::make_pose(0.5 * motor, 0, 0, a));     // arm
    m.append(sim::make_cylinder(0.022, 0.04, 8), sim::make_pose(motor + Vec3(0, 0, 0.025)));  // motor
    // A spinning propeller as the LiDAR sees it: a disc about 1.5 cm thick.
    m.append(sim::make_cylinder(0.127, 0.015, 20), sim::make_pose(motor + Vec3(0, 0, 0.05)));
  }
  for (int side : {-1, 1}) {  // landing gear: two legs and a skid per side
    for (int fb : {-1, 1})
      m.append(sim::make_box(Vec3(0.012, 0.012, 0.13)), sim::make_pose(Vec3(fb * 0.06, side * 0.09, -0.035)));
    m.append(sim::make_box(Vec3(0.2, 0.014, 0.014)), sim::make_pose(Vec3(0, side * 0.09, -0.093)));
  }
  auto pose = [flight](double t) {
    const Vec3 p = flight->position(t);
    // Thrust along the acceleration plus gravity; yaw held.
    Vec3 thrust = flight->acceleration(t) + Vec3(0, 0, 9.81);
    if (thrust.z() < 1.0) thrust.z() = 1.0;
    sim::Pose T = sim::Pose::Identity();
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), thrust.normalized()).toRotationMatrix();
    T.translation() = p;
    return T;
  };
  sim::Body b;
  b.name = name;
  b.kind = "quadcopter";
  b.reflectivity = 0.25f;
  b.parts.push_back(
      {"frame", std::move(m), std::make_shared<sim::FunctionTrajectory>(pose, flight->t0, t_end, name)});
  b.marker = sim::Body::Marker{0, Vec3::Zero()};  // motion capture tracks the body's centre (the frame origin)
  return b;
}

}  // namespace storm::scenarios
