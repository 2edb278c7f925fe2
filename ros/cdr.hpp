#pragma once
// ROS 2 messages without ROS 2: their definitions (the .msg text an MCAP `ros2msg` schema or a
// rosbag2 SQLite bag carries, or ours in ros/msg2/ for the types a Mid-360 rig records), and their
// CDR bytes (XCDR1, little- or big-endian, ROS 2's alignment: each scalar at a multiple of its size
// counted from the end of the 4-byte encapsulation header) turned into the ROS 1 wire format and
// back, field by field through the definition. So every ROS 1 decoder here (clouds, odometry, /tf,
// truth) reads ROS 2 recordings too, and every encoder writes them. The layouts differ in three
// ways only: CDR aligns, ends strings with a NUL, and its std_msgs/Header has no `seq`.
#include <cstdint>
#include <string>
#include <vector>

#include "ros/msg_def.hpp"

namespace storm::rosio {

/// "sensor_msgs/msg/PointCloud2" -> "sensor_msgs/PointCloud2" (a ROS 1 name passes unchanged).
std::string ros1_type_name(const std::string& ros2_type);
/// "sensor_msgs/PointCloud2" -> "sensor_msgs/msg/PointCloud2".
std::string ros2_type_name(const std::string& ros1_type);

/// A ROS 2 definition (`type` in either naming; the root's text, then "====" + "MSG: pkg/Type"
/// sections as rosbag2 and MCAP write them) parsed, with the ROS 2 forms a ROS 1 parser does not
/// take: default values, bounded strings and arrays (`string<=8`, `int32[<=4]`), `pkg/msg/Type`
/// names. Types are named in the ROS 1 way inside. Throws WireError naming the line.
MsgDefinitions parse_ros2_definition(const std::string& type, const std::string& text);
/// Our ROS 2 definition of `type` (ros/msg2/, then the types of ros/msg/ that ROS 2 shares), for
/// bags that carry none (SQLite rosbag2 before Jazzy). Throws WireError for a type we do not know.
const MsgDefinitions& ros2_builtin(const std::string& type);
/// The ROS 1 definition with the same fields (std_msgs/Header gains `seq`; builtin_interfaces'
/// Time and Duration become `time` and `duration`), for decoders that read through a definition.
MsgDefinitions ros1_equivalent(const MsgDefinitions& ros2);
/// The full ROS 2 text of a definition, as an MCAP `ros2msg` schema carries it.
std::string ros2_schema_text(const MsgDefinitions& ros2);

/// CDR <-> ROS 1 for one message type, compiled once from its ROS 2 definition.
class CdrTranscoder {
 public:
  explicit CdrTranscoder(const MsgDefinitions& ros2);
  /// A CDR message (with its encapsulation header) as ROS 1 bytes. Throws WireError: cut short, a
  /// length past the end, an encapsulation that is not plain CDR (XCDR2, parameter lists), more
  /// than 7 bytes after the message.
  [[nodiscard]] std::vector<uint8_t> to_ros1(const uint8_t* cdr, size_t size) const;
  /// ROS 1 bytes as little-endian CDR (header 00 01 00 00). Throws WireError when they do not
  /// hold one whole message.
  [[nodiscard]] std::vector<uint8_t> from_ros1(const uint8_t* ros1, size_t size) const;

  struct Op {
    enum Kind : uint8_t { scalar, string, message, header_seq } kind;
    uint8_t size = 0;  // scalar: bytes
    int array = MsgField::kNotArray;
    int sub = -1;      // message: its program
  };

 private:
  int compile(const MsgDefinitions& defs, const std::string& type);
  std::vector<std::vector<Op>> programs_;  // [0]: the root
  std::vector<std::string> names_;         // per program, its type
};

}  // namespace storm::rosio
