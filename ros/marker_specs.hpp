#pragma once
// What RViz and Foxglove draw for ground truth and detections, without ROS: per object a box, a
// label above it and, when it moves, an arrow of its velocity, after a DELETEALL that clears the
// last message's. Written as visualization_msgs/MarkerArray in the ROS 1 wire format (the layout
// ROS 1 and ROS 2 Humble share); ros/markers.hpp makes roscpp messages of the same.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "detector/tracker.hpp"
#include "harness/source.hpp"

namespace storm::rosio {

using Rgba = std::array<float, 4>;

struct MarkerSpec {
  enum Type : int32_t { arrow = 0, cube = 1, text_view_facing = 9 };
  enum Action : int32_t { add = 0, delete_all = 3 };
  std::string ns;
  int32_t id = 0;
  int32_t type = cube;
  int32_t action = add;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // orientation: identity
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();
  Rgba color{0, 0, 0, 0};
  std::vector<Eigen::Vector3d> points;
  std::string text;
};

/// A detector's name as a ROS graph name: [A-Za-z0-9_] only ("storm-ng" -> "storm_ng").
std::string ros_name(const std::string& name);

/// The colour of the i-th detector of a run (and of storm_node's detector, i = 0).
Rgba detector_colour(size_t i);

std::vector<MarkerSpec> truth_marker_specs(const std::vector<harness::TruthObject>& objects,
                                           const std::vector<std::string>& names);
std::vector<MarkerSpec> track_marker_specs(const std::vector<detector::Track>& tracks, const std::string& ns,
                                           const Rgba& colour);
/// visualization_msgs/MarkerArray, each marker stamped `stamp` in `frame_id`.
std::vector<uint8_t> encode_marker_array(const std::vector<MarkerSpec>& markers, double stamp, const std::string& frame_id);

}  // namespace storm::rosio
