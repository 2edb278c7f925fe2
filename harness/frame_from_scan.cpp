#include "harness/frame_from_scan.hpp"

namespace storm::harness {

detector::Frame frame_from_scan(const sim::Scan& scan) {
  detector::Frame f;
  f.t_start = scan.t_start;
  f.stamp = scan.stamp;
  f.points.reserve(scan.points.size());
  for (const auto& p : scan.points) f.points.push_back({p.x, p.y, p.z, p.intensity, p.t});
  // The detectors get the poses odometry reports: the estimate where the scenario has one.
  const auto& track = scan.odometry.poses.poses.empty() ? scan.sensor_poses : scan.odometry.poses;
  f.T_world_sensor = scan.odometry.poses.poses.empty() ? scan.T_world_sensor : scan.odometry.T_world_sensor;
  f.sensor_poses.t0 = track.t0;
  f.sensor_poses.dt = track.dt;
  f.sensor_poses.poses = track.poses;
  f.v_body = scan.odometry.v_body;
  return f;
}

}  // namespace storm::harness
