#include "ros/pose_msgs.hpp"

#include <fmt/format.h>

#include "ros/wire.hpp"

namespace storm::rosio {

namespace {

detector::Vec3 vec3(WireReader& r) {
  const double x = r.get<double>(), y = r.get<double>(), z = r.get<double>();
  return {x, y, z};
}

Eigen::Quaterniond quaternion(WireReader& r) {
  const double x = r.get<double>(), y = r.get<double>(), z = r.get<double>(), w = r.get<double>();
  return {w, x, y, z};
}

void put(WireWriter& w, const detector::Vec3& v) {
  w.put(v.x()), w.put(v.y()), w.put(v.z());
}

void put(WireWriter& w, const Eigen::Quaterniond& q) {
  w.put(q.x()), w.put(q.y()), w.put(q.z()), w.put(q.w());
}

void done(const WireReader& r, const char* type) {
  if (r.left() != 0) throw WireError(fmt::format("{}: {} bytes after the message's end", type, r.left()));
}

}  // namespace

OdometryMessage decode_odometry(const uint8_t* data, size_t size) {
  WireReader r(data, size);
  OdometryMessage m;
  const WireHeader h = read_header(r);
  m.stamp = h.stamp, m.frame_id = h.frame_id;
  m.child_frame_id = r.string();
  m.position = vec3(r);
  m.orientation = quaternion(r);
  r.bytes(36 * 8);  // covariance
  m.v_body = vec3(r);
  m.w_body = vec3(r);
  r.bytes(36 * 8);
  done(r, "nav_msgs/Odometry");
  return m;
}

std::vector<TransformMessage> decode_tf(const uint8_t* data, size_t size) {
  WireReader r(data, size);
  const uint32_t n = r.count(4 * 3 + 8 * 7);
  std::vector<TransformMessage> out(n);
  for (auto& x : out) {
    const WireHeader h = read_header(r);
    x.stamp = h.stamp, x.seq = h.seq, x.parent = h.frame_id;
    x.child = r.string();
    x.translation = vec3(r);
    x.rotation = quaternion(r);
  }
  done(r, "tf2_msgs/TFMessage");
  return out;
}

std::vector<uint8_t> encode_odometry(const OdometryMessage& m, uint32_t seq) {
  WireWriter w;
  write_header(w, seq, m.stamp, m.frame_id);
  w.string(m.child_frame_id);
  put(w, m.position);
  put(w, m.orientation);
  for (int k = 0; k < 36; ++k) w.put(0.0);
  put(w, m.v_body);
  put(w, m.w_body);
  for (int k = 0; k < 36; ++k) w.put(0.0);
  return w.take();
}

std::vector<uint8_t> encode_tf(const std::vector<TransformMessage>& transforms) {
  WireWriter w;
  w.put(static_cast<uint32_t>(transforms.size()));
  for (const auto& x : transforms) {
    write_header(w, x.seq, x.stamp, x.parent);
    w.string(x.child);
    put(w, x.translation);
    put(w, x.rotation);
  }
  return w.take();
}

}  // namespace storm::rosio
