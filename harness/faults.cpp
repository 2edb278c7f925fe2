#include "harness/faults.hpp"

#include <algorithm>
#include <cmath>

namespace storm::harness {

using scenarios::FaultSpec;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The same transform applied to a frame's pose and its whole track (world frame, on the left).
void move_poses(detector::Frame& f, const detector::Pose& by) {
  f.T_world_sensor = by * f.T_world_sensor;
  for (auto& p : f.sensor_poses.poses) p = by * p;
}

detector::Pose shift_and_yaw(const Eigen::Vector3d& t, double yaw_deg, const Eigen::Vector3d& about) {
  detector::Pose S = detector::Pose::Identity();
  S.linear() = Eigen::AngleAxisd(yaw_deg * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  S.translation() = about - S.linear() * about + t;  // yaw about the sensor, then the shift
  return S;
}

bool instant(const FaultSpec& f) { return f.type == "time_jump" || f.type == "odometry_step"; }

// The truth moved by C (world to the odometry's world), its boxes kept axis-aligned about the
// moved corners.
void move_truth(std::vector<TruthObject>& truth, const detector::Pose& C) {
  for (auto& o : truth) {
    o.center = C * o.center;
    o.reference = C * o.reference;
    o.velocity = C.linear() * o.velocity;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? o.box_max.x() : o.box_min.x(), (c & 2) ? o.box_max.y() : o.box_min.y(),
                                   (c & 4) ? o.box_max.z() : o.box_min.z());
      lo = lo.cwiseMin(C * corner), hi = hi.cwiseMax(C * corner);
    }
    o.box_min = lo, o.box_max = hi;
  }
}

}  // namespace

bool in_window(const FaultSpec& f, double t) {
  return instant(f) ? t >= f.at - 1e-9 : t >= f.at - 1e-9 && t <= f.at + f.duration + 1e-9;
}

FaultySource::FaultySource(std::unique_ptr<FrameSource> inner, std::vector<FaultSpec> faults, uint64_t seed)
    : inner_(std::move(inner)), faults_(std::move(faults)), seed_(seed) {
  log_.scans.assign(faults_.size(), 0);
  frozen_.assign(faults_.size(), std::nullopt);
}

std::mt19937_64 FaultySource::rng(size_t fault, uint64_t k) const {
  std::seed_seq s{static_cast<uint32_t>(seed_), static_cast<uint32_t>(seed_ >> 32), static_cast<uint32_t>(fault),
                  static_cast<uint32_t>(k), static_cast<uint32_t>(k >> 32), 0x6661756cu};
  return std::mt19937_64(s);
}

void FaultySource::odometry(size_t i, const FaultSpec& f, double t, uint64_t k, detector::Frame& frame) {
  const Eigen::Vector3d at = frame.T_world_sensor.translation();
  if (f.type == "odometry_step") {
    move_poses(frame, shift_and_yaw(Eigen::Vector3d(f.translation[0], f.translation[1], f.translation[2]), f.yaw_deg, at));
  } else if (f.type == "odometry_drift") {
    const double dt = std::min(t - f.at, f.duration);  // the drift stays after the window
    detector::Pose S = detector::Pose::Identity();
    S.translation() = Eigen::Vector3d(f.rate[0], f.rate[1], f.rate[2]) * dt;
    move_poses(frame, S);
  } else if (f.type == "odometry_noise") {
    auto g = rng(i, k);
    std::normal_distribution<double> n(0, 1);
    const Eigen::Vector3d d(f.sigma * n(g), f.sigma * n(g), f.sigma * n(g));
    move_poses(frame, shift_and_yaw(d, f.yaw_sigma_deg * n(g), at));
  } else if (f.type == "odometry_gap") {
    if (!frozen_[i]) frozen_[i] = last_pose_;  // the last pose published before the gap
    frame.T_world_sensor = *frozen_[i];
    for (auto& p : frame.sensor_poses.poses) p = *frozen_[i];
    frame.v_body = detector::Vec3::Zero();
  }
}

void FaultySource::points(size_t i, const FaultSpec& f, uint64_t k, detector::Frame& frame) {
  auto& pts = frame.points;
  if (f.type == "blinding") {
    if (!f.sector) {
      pts.clear();
      return;
    }
    const double a = (*f.sector)[0], b = (*f.sector)[1];
    pts.erase(std::remove_if(pts.begin(), pts.end(),
                             [&](const detector::FramePoint& p) {
                               double az = std::atan2(p.y, p.x) * 180 / kPi;  // -180 .. 180
                               while (az < a) az += 360;
                               return az <= b;
                             }),
              pts.end());
  } else if (f.type == "packet_loss") {
    auto g = rng(i, k);
    if (std::uniform_real_distribution<double>(0, 1)(g) >= f.probability) return;
    const double span = frame.stamp - frame.t_start;
    const double from = std::uniform_real_distribution<double>(0, std::max(0.0, span - f.burst))(g);
    pts.erase(std::remove_if(pts.begin(), pts.end(),
                             [&](const detector::FramePoint& p) { return p.t >= from && p.t < from + f.burst; }),
              pts.end());
  } else if (f.type == "dust") {
    // Motes in a ball about the sensor, beyond the Mid-360's 0.1 m blind zone, fired at random
    // times of the scan, weak returns.
    auto g = rng(i, k);
    std::uniform_real_distribution<double> u(0, 1);
    const double span = std::max(0.0, frame.stamp - frame.t_start);
    for (int n = 0; n < f.points; ++n) {
      const double r = 0.1 + (f.radius - 0.1) * std::cbrt(u(g));
      const double z = 2 * u(g) - 1, phi = 2 * kPi * u(g), s = std::sqrt(1 - z * z);
      pts.push_back({static_cast<float>(r * s * std::cos(phi)), static_cast<float>(r * s * std::sin(phi)),
                     static_cast<float>(r * z), static_cast<float>(5 * u(g)), static_cast<float>(span * u(g))});
    }
  }
}

SourceFrame FaultySource::get(uint64_t k) {
  SourceFrame sf = inner_->get(k);
  if (k == 0) t_first_ = sf.frame.t_start;
  const double t = sf.frame.stamp - t_first_;  // scenario time of the scan's stamp
  const detector::Pose T_before = sf.frame.T_world_sensor;  // the odometry before the faults
  double jump = 0;
  bool drop = false, duplicate = false, hold = false;
  for (size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!in_window(f, t)) continue;
    ++log_.scans[i];
    if (f.type.rfind("odometry_", 0) == 0) {
      odometry(i, f, t, k, sf.frame);
    } else if (f.type == "blinding" || f.type == "packet_loss" || f.type == "dust") {
      points(i, f, k, sf.frame);
    } else if (f.type == "time_jump") {
      jump += f.by;
    } else {
      auto g = rng(i, k);
      const bool hit = std::uniform_real_distribution<double>(0, 1)(g) < f.probability;
      if (f.type == "scan_drop") drop = drop || hit;
      if (f.type == "duplicate") duplicate = duplicate || hit;
      if (f.type == "out_of_order") hold = hold || hit;
    }
  }
  last_pose_ = sf.frame.T_world_sensor;
  // The truth is scored in the world the odometry gives: an odometry fault's error is moved onto
  // the truth, so that what is measured is the detector working with that odometry (a relocalised
  // map's frame is the robot's world from then on), not the estimate's error itself.
  const detector::Pose C = sf.frame.T_world_sensor * T_before.inverse();
  if (!C.isApprox(detector::Pose::Identity(), 1e-12)) {
    move_truth(sf.truth, C);
    sf.sensor_truth = C * sf.sensor_truth.value_or(T_before);
  }
  if (jump != 0) {
    sf.true_stamp = sf.frame.stamp;
    sf.frame.t_start += jump;
    sf.frame.stamp += jump;
    sf.frame.sensor_poses.t0 += jump;
  }
  if (held_) {  // the scan held back by out_of_order arrives after this one
    sf.late.push_back(std::move(*held_));
    held_.reset();
  }
  if (drop) {
    sf.delivered = false;
  } else if (hold && k + 1 < frames()) {
    held_ = sf.frame;
    sf.delivered = false;
  } else if (duplicate) {
    sf.late.insert(sf.late.begin(), sf.frame);
  }
  return sf;
}

}  // namespace storm::harness
