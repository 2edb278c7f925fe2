#pragma once
// ROS 1 bags as a frame source (storm replay BAG): a point-cloud topic (sensor_msgs/PointCloud2
// with any per-point time field, or livox_ros_driver2/CustomMsg through the definition the bag
// carries), the sensor's poses from nav_msgs/Odometry or a /tf chain interpolated per point, and
// ground truth from storm_sil/Truth where the bag has it (storm simulate --format rosbag).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "harness/external.hpp"
#include "harness/source.hpp"
#include "ros/bag_files.hpp"

namespace storm::rosio {

struct BagOptions {
  std::string topic;       // the cloud topic; empty: the bag's one cloud topic
  std::string odom_topic;  // nav_msgs/Odometry; empty: the bag's one Odometry topic, if any
  std::string world_frame, sensor_frame;  // --frames WORLD,SENSOR: poses from /tf (+ /tf_static)
  bool is_static = false;  // a sensor at rest at the world origin: no poses read
  /// s: a longer gap between two poses inside their span is an error (scans in it would be
  /// interpolated across it); scans outside the span are skipped with one warning.
  double max_pose_gap = 0.5;
};

/// The frames of `bags` (one sequence, in time order). Checks the topics, reads every pose and
/// truth message first; a cloud that does not decode, stamps going back, no scan within the poses'
/// span, or a gap in the poses longer than max_pose_gap throw harness::InputError naming the file,
/// topic and stamp. Scans before the first pose or after the last (a recording's ragged ends) are
/// skipped: `skipped` gets the one warning line that says how many and where (empty: none).
/// `summary` gets what was chosen (topics, the time convention), for the user.
std::unique_ptr<harness::FrameSource> bag_source(const std::vector<std::filesystem::path>& bags,
                                                 const BagOptions& options, harness::SourceInfo& info,
                                                 std::string& summary);

}  // namespace storm::rosio

namespace storm::rosio {

/// Detections recorded as storm_sil/Detections (storm_node's output recorded by `rosbag record`,
/// or storm run --out's detections.bag): "FILE.bag" (its one Detections topic) or
/// "FILE.bag:TOPIC". Throws harness::InputError naming the file and the topics it has.
std::shared_ptr<harness::RecordedDetections> read_detections_bag(const std::string& spec);

}  // namespace storm::rosio
