#include "ros/markers.hpp"

#include <algorithm>
#include <cmath>

namespace storm::rosio {

namespace {

geometry_msgs::Point point(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x(), p.y = v.y(), p.z = v.z();
  return p;
}

// The same markers as roscpp messages.
visualization_msgs::MarkerArray to_ros(const std::vector<MarkerSpec>& specs, const ros::Time& stamp,
                                       const std::string& frame_id) {
  visualization_msgs::MarkerArray out;
  for (const auto& s : specs) {
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = frame_id;
    m.ns = s.ns, m.id = s.id, m.type = s.type, m.action = s.action;
    m.pose.position = point(s.position);
    m.pose.orientation.w = s.action == MarkerSpec::delete_all ? 0 : 1;
    m.scale.x = s.scale.x(), m.scale.y = s.scale.y(), m.scale.z = s.scale.z();
    m.color.r = s.color[0], m.color.g = s.color[1], m.color.b = s.color[2], m.color.a = s.color[3];
    for (const auto& p : s.points) m.points.push_back(point(p));
    m.text = s.text;
    out.markers.push_back(m);
  }
  return out;
}

}  // namespace

visualization_msgs::MarkerArray truth_markers(const std::vector<harness::TruthObject>& objects,
                                              const std::vector<std::string>& names, const ros::Time& stamp,
                                              const std::string& frame_id) {
  return to_ros(truth_marker_specs(objects, names), stamp, frame_id);
}

visualization_msgs::MarkerArray track_markers(const std::vector<detector::Track>& tracks, const std::string& ns,
                                              const Rgba& colour, const ros::Time& stamp, const std::string& frame_id) {
  return to_ros(track_marker_specs(tracks, ns, colour), stamp, frame_id);
}

ros::Time ros_time(double seconds) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(std::max<long long>(1, std::llround(seconds * 1e9))));
  return t;
}

}  // namespace storm::rosio
