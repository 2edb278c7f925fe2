#pragma once
// nav_msgs/Odometry and tf2_msgs/TFMessage in the ROS 1 wire format, read and written without
// ROS (a ROS 2 message reaches them transcoded, ros/cdr.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "detector/frame.hpp"

namespace storm::rosio {

struct OdometryMessage {
  double stamp = 0;
  std::string frame_id, child_frame_id;
  detector::Vec3 position = detector::Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // as sent: not normalised
  detector::Vec3 v_body = detector::Vec3::Zero(), w_body = detector::Vec3::Zero();
};

struct TransformMessage {
  double stamp = 0;
  uint32_t seq = 0;  // its header's
  std::string parent, child;
  detector::Vec3 translation = detector::Vec3::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// Throws WireError (cut short, trailing bytes).
OdometryMessage decode_odometry(const uint8_t* data, size_t size);
std::vector<TransformMessage> decode_tf(const uint8_t* data, size_t size);
std::vector<uint8_t> encode_odometry(const OdometryMessage& m, uint32_t seq);
std::vector<uint8_t> encode_tf(const std::vector<TransformMessage>& transforms);

}  // namespace storm::rosio
