#include "ros/markers.hpp"

#include <cmath>

#include <fmt/format.h>

namespace storm::rosio {

namespace {

visualization_msgs::Marker base(const std::string& ns, int id, int type, const Rgba& c, const ros::Time& stamp,
                                const std::string& frame_id) {
  visualization_msgs::Marker m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1;
  m.color.r = c[0], m.color.g = c[1], m.color.b = c[2], m.color.a = c[3];
  return m;
}

geometry_msgs::Point point(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x(), p.y = v.y(), p.z = v.z();
  return p;
}

// A box (at least 0.2 m a side, so that a point detection shows), a label above it and, when it
// moves, an arrow of its velocity (1 s of travel) from `from`.
void add_object(visualization_msgs::MarkerArray& out, const std::string& ns, uint32_t id, const Eigen::Vector3d& lo,
                const Eigen::Vector3d& hi, const Eigen::Vector3d& from, const Eigen::Vector3d& velocity,
                const std::string& label, const Rgba& c, const ros::Time& stamp, const std::string& frame_id) {
  const int key = static_cast<int>(id % 0x7fffffff);
  auto box = base(ns, key, visualization_msgs::Marker::CUBE, {c[0], c[1], c[2], 0.35f}, stamp, frame_id);
  box.pose.position = point(0.5 * (lo + hi));
  const Eigen::Vector3d size = (hi - lo).cwiseMax(0.2);
  box.scale.x = size.x(), box.scale.y = size.y(), box.scale.z = size.z();
  out.markers.push_back(box);
  auto text = base(ns + "/labels", key, visualization_msgs::Marker::TEXT_VIEW_FACING, c, stamp, frame_id);
  text.pose.position = point(Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), std::max(hi.z(), lo.z() + 0.2) + 0.25));
  text.scale.z = 0.25;
  text.text = label;
  out.markers.push_back(text);
  if (velocity.norm() > 0.05) {
    auto arrow = base(ns + "/velocity", key, visualization_msgs::Marker::ARROW, c, stamp, frame_id);
    arrow.points = {point(from), point(from + velocity)};
    arrow.scale.x = 0.05, arrow.scale.y = 0.1, arrow.scale.z = 0.1;
    out.markers.push_back(arrow);
  }
}

visualization_msgs::MarkerArray cleared(const ros::Time& stamp, const std::string& frame_id) {
  visualization_msgs::MarkerArray a;
  visualization_msgs::Marker clear;
  clear.header.stamp = stamp;
  clear.header.frame_id = frame_id;
  clear.action = visualization_msgs::Marker::DELETEALL;
  a.markers.push_back(clear);
  return a;
}

}  // namespace

Rgba detector_colour(size_t i) {
  static const Rgba palette[] = {{0.12f, 0.47f, 0.71f, 1}, {1.0f, 0.50f, 0.05f, 1}, {0.84f, 0.15f, 0.16f, 1},
                                 {0.58f, 0.40f, 0.74f, 1}, {0.55f, 0.34f, 0.29f, 1}, {0.89f, 0.47f, 0.76f, 1}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

visualization_msgs::MarkerArray truth_markers(const std::vector<harness::TruthObject>& objects,
                                              const std::vector<std::string>& names, const ros::Time& stamp,
                                              const std::string& frame_id) {
  auto out = cleared(stamp, frame_id);
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    const std::string label = fmt::format("{} {} ({}) {:.1f} m/s", o.id, i < names.size() ? names[i] : "", o.kind,
                                          o.velocity.norm());
    add_object(out, "truth", o.id, o.box_min, o.box_max, o.reference, o.velocity, label, {0.17f, 0.63f, 0.17f, 1},
               stamp, frame_id);
  }
  return out;
}

visualization_msgs::MarkerArray track_markers(const std::vector<detector::Track>& tracks, const std::string& ns,
                                              const Rgba& colour, const ros::Time& stamp, const std::string& frame_id) {
  auto out = cleared(stamp, frame_id);
  for (const auto& t : tracks)
    add_object(out, ns, t.id, t.box_min, t.box_max, t.position, t.velocity,
               fmt::format("{} #{} {:.1f} m/s", ns, t.id, t.velocity.norm()), colour, stamp, frame_id);
  return out;
}

ros::Time ros_time(double seconds) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(std::max<long long>(1, std::llround(seconds * 1e9))));
  return t;
}

}  // namespace storm::rosio
