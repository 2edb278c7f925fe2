#include "ros/sim_messages.hpp"

#include <algorithm>
#include <cmath>

#include "ros/wire.hpp"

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

TransformMessage transform(double t, const std::string& parent, const std::string& child, const detector::Pose& T,
                           uint32_t seq) {
  TransformMessage x;
  x.stamp = t, x.seq = seq, x.parent = parent, x.child = child;
  x.translation = T.translation();
  x.rotation = Eigen::Quaterniond(T.linear());
  return x;
}

namespace {

// sensor_msgs/Image, ROS 1 bytes.
std::vector<uint8_t> image(double stamp, uint32_t seq, uint32_t w, uint32_t h, const std::string& encoding,
                           uint32_t bytes_per_pixel, const std::vector<uint8_t>& data) {
  WireWriter out;
  write_header(out, seq, stamp, kCameraFrame);
  out.put(h), out.put(w);
  out.string(encoding);
  out.put(uint8_t{0});
  out.put(w * bytes_per_pixel);
  out.put(static_cast<uint32_t>(data.size()));
  out.bytes(data.data(), data.size());
  return out.take();
}

// sensor_msgs/CameraInfo of a pinhole camera without distortion, ROS 1 bytes.
std::vector<uint8_t> camera_info(double stamp, uint32_t seq, const sim::CameraFrame& f) {
  const auto& k = f.intrinsics;
  WireWriter out;
  write_header(out, seq, stamp, kCameraFrame);
  out.put(static_cast<uint32_t>(k.height)), out.put(static_cast<uint32_t>(k.width));
  out.string("plumb_bob");
  out.put(uint32_t{5});
  for (int i = 0; i < 5; ++i) out.put(0.0);
  for (double v : {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}) out.put(v);
  for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) out.put(v);
  for (double v : {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0}) out.put(v);
  out.put(uint32_t{0}), out.put(uint32_t{0});  // binning
  out.put(uint32_t{0}), out.put(uint32_t{0}), out.put(uint32_t{0}), out.put(uint32_t{0}), out.put(uint8_t{0});  // roi
  return out.take();
}

}  // namespace

CameraMessages camera_messages(const sim::CameraFrame& f) {
  const size_t n = f.depth.size();
  std::vector<uint8_t> depth(2 * n), inst(2 * n), grey(n);
  for (size_t i = 0; i < n; ++i) {
    const auto mm = static_cast<uint16_t>(std::clamp(std::lround(f.depth[i] * 1000.0), 0L, 65535L));
    depth[2 * i] = static_cast<uint8_t>(mm & 0xff), depth[2 * i + 1] = static_cast<uint8_t>(mm >> 8);
    inst[2 * i] = static_cast<uint8_t>(f.instance[i] & 0xff), inst[2 * i + 1] = static_cast<uint8_t>(f.instance[i] >> 8);
    grey[i] = f.shade[i];
  }
  const auto W = static_cast<uint32_t>(f.intrinsics.width), H = static_cast<uint32_t>(f.intrinsics.height);
  const auto seq = static_cast<uint32_t>(f.index);
  return {image(f.stamp, seq, W, H, "16UC1", 2, depth), image(f.stamp, seq, W, H, "mono8", 1, grey),
          image(f.stamp, seq, W, H, "16UC1", 2, inst), camera_info(f.stamp, seq, f)};
}

}  // namespace storm::rosio
