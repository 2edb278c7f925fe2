#pragma once
// What RViz and Foxglove draw for ground truth and detections: visualization_msgs/MarkerArray
// with a box, a label and a velocity arrow per object, cleared first every message.
#include <array>
#include <string>
#include <vector>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "ros/marker_specs.hpp"

namespace storm::rosio {

visualization_msgs::MarkerArray truth_markers(const std::vector<harness::TruthObject>& objects,
                                              const std::vector<std::string>& names, const ros::Time& stamp,
                                              const std::string& frame_id);
visualization_msgs::MarkerArray track_markers(const std::vector<detector::Track>& tracks, const std::string& ns,
                                              const Rgba& colour, const ros::Time& stamp, const std::string& frame_id);

/// ROS time of `seconds` (>= 0), at least ros::TIME_MIN (a bag holds no message at time 0).
ros::Time ros_time(double seconds);

}  // namespace storm::rosio
