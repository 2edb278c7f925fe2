#include "ros/storm_msgs.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ros/wire.hpp"

namespace storm::rosio {

namespace {

void put_vec(WireWriter& w, const Eigen::Vector3d& v) {
  w.put(v.x());
  w.put(v.y());
  w.put(v.z());
}

Eigen::Vector3d get_vec(WireReader& r, const char* what) {
  Eigen::Vector3d v;
  v.x() = r.get<double>();
  v.y() = r.get<double>();
  v.z() = r.get<double>();
  if (!v.allFinite()) throw WireError(fmt::format("{} is not finite", what));
  return v;
}

void expect_end(const WireReader& r, const char* type) {
  if (r.left()) throw WireError(fmt::format("{}: {} bytes after the message's end", type, r.left()));
}

}  // namespace

std::vector<uint8_t> encode_truth(const TruthMessage& m, uint32_t seq) {
  WireWriter w;
  write_header(w, seq, m.stamp, m.frame_id);
  w.put(m.scan_start);
  w.put(m.scan_end);
  put_vec(w, m.sensor.translation());
  const Eigen::Quaterniond q(m.sensor.linear());
  for (double c : {q.x(), q.y(), q.z(), q.w()}) w.put(c);
  w.put(static_cast<uint32_t>(m.objects.size()));
  for (size_t i = 0; i < m.objects.size(); ++i) {
    const auto& o = m.objects[i];
    w.put(o.id);
    w.string(i < m.names.size() ? m.names[i] : std::string());
    w.string(o.kind);
    for (const auto* v : {&o.center, &o.reference, &o.box_min, &o.box_max, &o.velocity}) put_vec(w, *v);
    w.put(o.returns);
    w.put(std::isfinite(o.proximity) ? o.proximity : -1.0);
  }
  return w.take();
}

TruthMessage decode_truth(const uint8_t* data, size_t size) {
  WireReader r(data, size);
  TruthMessage m;
  const WireHeader h = read_header(r);
  m.stamp = h.stamp;
  m.frame_id = h.frame_id;
  m.scan_start = r.get<double>();
  m.scan_end = r.get<double>();
  if (!std::isfinite(m.scan_start) || !std::isfinite(m.scan_end) || m.scan_end < m.scan_start)
    throw WireError(fmt::format("scan_start {} and scan_end {}: not finite, or the end before the start", m.scan_start,
                                m.scan_end));
  const Eigen::Vector3d p = get_vec(r, "the sensor position");
  double q[4];
  for (double& c : q) c = r.get<double>();
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!(std::abs(quat.norm() - 1) < 1e-3)) throw WireError("the sensor orientation is not a unit quaternion");
  m.sensor = detector::Pose::Identity();
  m.sensor.linear() = quat.normalized().toRotationMatrix();
  m.sensor.translation() = p;
  // Each object is at least 4 + 4 + 4 + 5 * 24 + 4 + 8 bytes.
  const uint32_t n = r.count(144);
  for (uint32_t i = 0; i < n; ++i) {
    harness::TruthObject o;
    o.id = r.get<uint32_t>();
    m.names.push_back(r.string());
    o.kind = r.string();
    o.center = get_vec(r, "an object's centre");
    o.reference = get_vec(r, "an object's reference point");
    o.box_min = get_vec(r, "an object's box");
    o.box_max = get_vec(r, "an object's box");
    o.velocity = get_vec(r, "an object's velocity");
    o.returns = r.get<uint32_t>();
    const double prox = r.get<double>();
    o.proximity = prox < 0 ? std::numeric_limits<double>::infinity() : prox;
    if (!std::isfinite(prox)) throw WireError("an object's proximity is not finite");
    m.objects.push_back(std::move(o));
  }
  expect_end(r, kTruthType);
  return m;
}

std::vector<uint8_t> encode_detections(const DetectionsMessage& m, uint32_t seq) {
  WireWriter w;
  write_header(w, seq, m.stamp, m.frame_id);
  w.string(m.detector);
  w.put(static_cast<uint32_t>(m.tracks.size()));
  for (const auto& t : m.tracks) {
    w.put(t.id);
    for (const auto* v : {&t.position, &t.velocity, &t.box_min, &t.box_max}) put_vec(w, *v);
  }
  return w.take();
}

DetectionsMessage decode_detections(const uint8_t* data, size_t size) {
  WireReader r(data, size);
  DetectionsMessage m;
  const WireHeader h = read_header(r);
  m.stamp = h.stamp;
  m.frame_id = h.frame_id;
  m.detector = r.string();
  const uint32_t n = r.count(4 + 4 * 24);
  for (uint32_t i = 0; i < n; ++i) {
    detector::Track t;
    t.id = r.get<uint32_t>();
    t.position = get_vec(r, "a detection's position");
    t.velocity = get_vec(r, "a detection's velocity");
    t.box_min = get_vec(r, "a detection's box");
    t.box_max = get_vec(r, "a detection's box");
    m.tracks.push_back(t);
  }
  expect_end(r, kDetectionsType);
  return m;
}

}  // namespace storm::rosio
