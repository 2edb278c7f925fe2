#include "harness/frame_from_scan.hpp"

namespace storm::harness {

detector::Frame frame_from_scan(const sim::Scan& scan) {
  detector::Frame f;
  f.t_start = scan.t_start;
  f.stamp = scan.stamp;
  f.points.reserve(scan.points.size());
  for (const auto& p : scan.points) f.points.push_back({p.x, p.y, p.z, p.intensity, p.t});
  f.T_world_sensor = scan.T_world_sensor;
  f.sensor_poses.t0 = scan.sensor_poses.t0;
  f.sensor_poses.dt = scan.sensor_poses.dt;
  f.sensor_poses.poses = scan.sensor_poses.poses;
  f.v_body = scan.odometry.v_body;
  return f;
}

}  // namespace storm::harness
