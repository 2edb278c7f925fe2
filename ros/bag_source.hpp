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
#include "ros/recording_source.hpp"

namespace storm::rosio {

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
