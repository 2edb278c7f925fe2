#include "ros/sim_messages.hpp"

#include <cmath>

namespace storm::rosio {

std::vector<LivoxPoint> livox_points(const sim::Scan& scan) {
  std::vector<LivoxPoint> points;
  points.reserve(scan.points.size());
  for (const auto& p : scan.points)
    points.push_back({p.x, p.y, p.z, p.intensity, 0, static_cast<uint8_t>(p.line),
                      static_cast<uint32_t>(std::llround(static_cast<double>(p.t) * 1e9))});
  return points;
}

std::vector<OdometryMessage> odometry_samples(const sim::Scan& scan, const std::string& world, const std::string& sensor) {
  const auto& track = scan.odometry.poses.poses.empty() ? scan.sensor_poses : scan.odometry.poses;
  const size_t n = track.poses.size();
  std::vector<size_t> samples;
  for (size_t j = 0; j + 1 < n; j += 10) samples.push_back(j);
  if (n) samples.push_back(n - 1);
  std::vector<OdometryMessage> out;
  for (const size_t j : samples) {
    OdometryMessage odom;
    odom.stamp = track.t0 + track.dt * static_cast<double>(j);
    odom.frame_id = world, odom.child_frame_id = sensor;
    odom.position = track.poses[j].translation();
    odom.orientation = Eigen::Quaterniond(track.poses[j].linear());
    odom.v_body = scan.odometry.v_body, odom.w_body = scan.odometry.w_body;
    out.push_back(odom);
  }
  return out;
}

TruthMessage truth_message(const sim::Scan& scan, const std::string& world) {
  TruthMessage truth;
  truth.stamp = scan.stamp, truth.scan_start = scan.t_start, truth.scan_end = scan.stamp;
  truth.frame_id = world;
  truth.sensor = scan.T_world_sensor;
  for (const auto& a : scan.truth) {
    harness::TruthObject o;
    o.id = a.id, o.kind = a.kind, o.center = a.center, o.reference = a.reference;
    o.box_min = a.box.min, o.box_max = a.box.max, o.velocity = a.velocity, o.returns = a.returns, o.proximity = a.proximity;
    truth.objects.push_back(o);
    truth.names.push_back(a.name);
  }
  return truth;
}

}  // namespace storm::rosio
