#pragma once
// A recording's messages (ros/message_store.hpp: ROS 1 bags, rosbag2 MCAP or SQLite) as a frame
// source (storm replay): a point-cloud topic (sensor_msgs/PointCloud2 with any per-point time
// field, or livox_ros_driver2/CustomMsg through its definition), the sensor's poses from
// nav_msgs/Odometry or a /tf chain interpolated per point, and ground truth from storm_sil/Truth
// where the recording has it (storm simulate --format rosbag or mcap).
#include <memory>
#include <string>

#include "harness/source.hpp"
#include "ros/message_store.hpp"

namespace storm::rosio {

struct BagOptions {
  std::string topic;       // the cloud topic; empty: the recording's one cloud topic
  std::string odom_topic;  // nav_msgs/Odometry; empty: the recording's one Odometry topic, if any
  std::string world_frame, sensor_frame;  // --frames WORLD,SENSOR: poses from /tf (+ /tf_static)
  bool is_static = false;  // a sensor at rest at the world origin: no poses read
  /// s: a longer gap between two poses inside their span is an error (scans in it would be
  /// interpolated across it); scans outside the span are skipped with one warning.
  double max_pose_gap = 0.5;
};

/// The frames of `store`; `label` names the recording in results (its file's stem or folder).
/// Checks the topics, reads every pose and truth message first; a cloud that does not decode,
/// stamps going back, no scan within the poses' span, or a gap in the poses longer than
/// max_pose_gap throw harness::InputError naming the file, topic and stamp. Scans before the first
/// pose or after the last (a recording's ragged ends) are skipped: info.skipped gets the one
/// warning line that says how many and where (empty: none). `summary` gets what was chosen
/// (topics, the time convention), for the user.
std::unique_ptr<harness::FrameSource> recording_source(std::unique_ptr<MessageStore> store, const std::string& label,
                                                       const BagOptions& options, harness::SourceInfo& info,
                                                       std::string& summary);

}  // namespace storm::rosio
