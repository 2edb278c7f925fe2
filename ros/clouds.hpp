#pragma once
// LiDAR frames from their serialized messages, without ROS: sensor_msgs/PointCloud2 with any
// per-point time field (livox_ros_driver2's float64 `timestamp` in absolute ns, its uint32
// `offset_time` in ns since the header stamp, Ouster's uint32 `t` in ns, Velodyne's float32 `time`
// in s, relative), and livox_ros_driver2/CustomMsg read through the definition its bag or
// publisher carries. And the two layouts written (storm simulate --format rosbag).
#include <cstdint>
#include <string>
#include <vector>

#include "ros/msg_def.hpp"

namespace storm::rosio {

struct CloudPoint {
  float x, y, z;     // m, sensor frame
  float intensity;   // 0..255
  double time;       // s, absolute: when the point was fired
  uint8_t tag = 0, line = 0;
};

enum class TimeKind { none, absolute_ns, absolute_s, relative_ns, relative_s };

struct Cloud {
  double header_stamp = 0;  // s
  std::string frame_id;
  std::vector<CloudPoint> points;  // the finite ones, in message order
  size_t nan_points = 0;           // left out: no return (a coordinate NaN or infinite, or exactly
                                   // (0, 0, 0), which Livox and Ouster drivers send for an empty slot)
  std::string time_field;          // the field the times came from, empty: none
  std::string time_type;           // its type (float64, uint32, ...)
  TimeKind time_kind = TimeKind::none;
};

/// "time field 'timestamp' (float64, absolute ns)", or "no per-point time field: one instant".
std::string describe_time(const Cloud& cloud);

/// The names a per-point time field may have, in the order they are looked for.
const std::vector<std::string>& time_field_names();

/// A sensor_msgs/PointCloud2 message's bytes. Throws WireError: cut short, no float x/y/z, a point
/// past the data, big-endian data, a time field of a type that is not a number, a non-finite time.
Cloud decode_pointcloud2(const uint8_t* data, size_t size);

/// A livox_ros_driver2/CustomMsg's bytes, read field by field through `defs` (the definition the
/// bag or publisher carries: header, timebase, points of offset_time, x, y, z, reflectivity, ...).
Cloud decode_livox_custom(const MsgDefinitions& defs, const uint8_t* data, size_t size);

struct LivoxPoint {
  float x, y, z;
  float reflectivity;  // 0..255
  uint8_t tag, line;
  uint32_t offset_ns;  // since the frame's first point
};

/// livox_ros_driver2's PointCloud2 layout (x y z intensity float32, tag line uint8, timestamp
/// float64 absolute ns; 26 bytes a point, unorganised), header stamp `t0` (the first point).
std::vector<uint8_t> encode_livox_pointcloud2(double t0, uint32_t seq, const std::string& frame_id,
                                              const std::vector<LivoxPoint>& points);
/// livox_ros_driver2/CustomMsg, timebase `t0`.
std::vector<uint8_t> encode_livox_custom(double t0, uint32_t seq, const std::string& frame_id,
                                         const std::vector<LivoxPoint>& points);

}  // namespace storm::rosio
