#include "ros/marker_specs.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "ros/wire.hpp"

namespace storm::rosio {

namespace {

MarkerSpec base(const std::string& ns, int32_t id, int32_t type, const Rgba& c) {
  MarkerSpec m;
  m.ns = ns, m.id = id, m.type = type, m.color = c;
  return m;
}

// A box (at least 0.2 m a side, so that a point detection shows), a label above it and, when it
// moves, an arrow of its velocity (1 s of travel) from `from`.
void add_object(std::vector<MarkerSpec>& out, const std::string& ns, uint32_t id, const Eigen::Vector3d& lo,
                const Eigen::Vector3d& hi, const Eigen::Vector3d& from, const Eigen::Vector3d& velocity,
                const std::string& label, const Rgba& c) {
  const auto key = static_cast<int32_t>(id % 0x7fffffff);
  auto box = base(ns, key, MarkerSpec::cube, {c[0], c[1], c[2], 0.35f});
  box.position = 0.5 * (lo + hi);
  box.scale = (hi - lo).cwiseMax(0.2);
  out.push_back(box);
  auto text = base(ns + "/labels", key, MarkerSpec::text_view_facing, c);
  text.position = Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), std::max(hi.z(), lo.z() + 0.2) + 0.25);
  text.scale.z() = 0.25;
  text.text = label;
  out.push_back(text);
  if (velocity.norm() > 0.05) {
    auto a = base(ns + "/velocity", key, MarkerSpec::arrow, c);
    a.points = {from, from + velocity};
    a.scale = Eigen::Vector3d(0.05, 0.1, 0.1);
    out.push_back(a);
  }
}

std::vector<MarkerSpec> cleared() {
  MarkerSpec clear;  // as a default-constructed Marker: type 0, no colour
  clear.type = MarkerSpec::arrow;
  clear.action = MarkerSpec::delete_all;
  return {clear};
}

void put3(WireWriter& w, const Eigen::Vector3d& v) { w.put(v.x()), w.put(v.y()), w.put(v.z()); }

}  // namespace

std::string ros_name(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out.front()))) out = "d_" + out;
  return out;
}

Rgba detector_colour(size_t i) {
  static const Rgba palette[] = {{0.12f, 0.47f, 0.71f, 1}, {1.0f, 0.50f, 0.05f, 1}, {0.84f, 0.15f, 0.16f, 1},
                                 {0.58f, 0.40f, 0.74f, 1}, {0.55f, 0.34f, 0.29f, 1}, {0.89f, 0.47f, 0.76f, 1}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

std::vector<MarkerSpec> truth_marker_specs(const std::vector<harness::TruthObject>& objects,
                                           const std::vector<std::string>& names) {
  auto out = cleared();
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    const std::string label = fmt::format("{} {} ({}) {:.1f} m/s", o.id, i < names.size() ? names[i] : "", o.kind,
                                          o.velocity.norm());
    add_object(out, "truth", o.id, o.box_min, o.box_max, o.reference, o.velocity, label, {0.17f, 0.63f, 0.17f, 1});
  }
  return out;
}

std::vector<MarkerSpec> track_marker_specs(const std::vector<detector::Track>& tracks, const std::string& ns,
                                           const Rgba& colour) {
  auto out = cleared();
  for (const auto& t : tracks)
    add_object(out, ns, t.id, t.box_min, t.box_max, t.position, t.velocity,
               fmt::format("{} #{} {:.1f} m/s", ns, t.id, t.velocity.norm()), colour);
  return out;
}

std::vector<uint8_t> encode_marker_array(const std::vector<MarkerSpec>& markers, double stamp, const std::string& frame_id) {
  WireWriter w;
  w.put(static_cast<uint32_t>(markers.size()));
  for (const auto& m : markers) {
    write_header(w, 0, stamp, frame_id);
    w.string(m.ns);
    w.put(m.id), w.put(m.type), w.put(m.action);
    put3(w, m.position);
    for (double q : {0.0, 0.0, 0.0, 1.0}) w.put(q);
    put3(w, m.scale);
    for (float c : m.color) w.put(c);
    w.put(int32_t{0}), w.put(int32_t{0});  // lifetime: forever
    w.put(uint8_t{0});                     // frame_locked
    w.put(static_cast<uint32_t>(m.points.size()));
    for (const auto& p : m.points) put3(w, p);
    w.put(uint32_t{0});  // colors
    w.string(m.text);
    w.string("");          // mesh_resource
    w.put(uint8_t{0});     // mesh_use_embedded_materials
  }
  return w.take();
}

}  // namespace storm::rosio
