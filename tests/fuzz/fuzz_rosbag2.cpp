// ROS 2 recordings (ros/: storm::rosmsg): an input that starts with MCAP's magic is an MCAP file
// (records, chunks of any compression, indexes, schemas), every message of every channel with a
// ros2msg schema transcoded through it; any other input is one CDR message of the type its first
// byte picks (PointCloud2, CustomMsg, Odometry, TFMessage, Truth, Image, CameraInfo, MarkerArray),
// transcoded through our definition and decoded as the replay would. Each either reads or throws
// harness::InputError / WireError.
#include <cstdint>
#include <cstring>
#include <string>

#include "harness/errors.hpp"
#include "ros/cdr.hpp"
#include "ros/clouds.hpp"
#include "ros/pose_msgs.hpp"
#include "ros/rosbag2_files.hpp"
#include "ros/scan_frames.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

namespace {

using namespace storm::rosio;

void mcap(const uint8_t* data, size_t size) {
  const auto f = open_mcap_bytes("fuzz.mcap", std::vector<uint8_t>(data, data + size));
  std::vector<int> all;
  std::vector<std::unique_ptr<CdrTranscoder>> cdr;
  for (const auto& c : f->channels()) {
    all.push_back(static_cast<int>(cdr.size()));
    try {
      cdr.push_back(c.schema.empty() ? nullptr : std::make_unique<CdrTranscoder>(parse_ros2_definition(c.type, c.schema)));
    } catch (const WireError&) {
      cdr.push_back(nullptr);
    }
  }
  auto cursor = f->read(all);
  RawMessage m;
  while (cursor->next(m)) {
    if (const auto& t = cdr[static_cast<size_t>(m.channel)]) {
      try {
        (void)t->to_ros1(m.data, m.size);
      } catch (const WireError&) {
      }
    }
  }
}

void one_message(uint8_t which, const uint8_t* msg, size_t n) {
  static const char* types[] = {"sensor_msgs/PointCloud2", "livox_ros_driver2/CustomMsg", "nav_msgs/Odometry",
                                "tf2_msgs/TFMessage",       "storm_sil/Truth",             "sensor_msgs/Image",
                                "sensor_msgs/CameraInfo",   "visualization_msgs/MarkerArray"};
  const std::string type = types[which % 8];
  static std::map<std::string, CdrTranscoder> cache;
  auto it = cache.find(type);
  if (it == cache.end()) it = cache.emplace(type, CdrTranscoder(ros2_builtin(type))).first;
  const auto ros1 = it->second.to_ros1(msg, n);
  switch (which % 8) {
    case 0: (void)make_frame(decode_pointcloud2(ros1.data(), ros1.size()), nullptr); break;
    case 1: {
      static const auto defs = ros1_equivalent(ros2_builtin(type));
      (void)make_frame(decode_livox_custom(defs, ros1.data(), ros1.size()), nullptr);
      break;
    }
    case 2: (void)decode_odometry(ros1.data(), ros1.size()); break;
    case 3: (void)decode_tf(ros1.data(), ros1.size()); break;
    case 4: (void)decode_truth(ros1.data(), ros1.size()); break;
    default: (void)it->second.from_ros1(ros1.data(), ros1.size());  // and back
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  try {
    if (size >= 8 && std::memcmp(data, "\x89MCAP0\r\n", 8) == 0)
      mcap(data, size);
    else
      one_message(data[0], data + 1, size - 1);
  } catch (const WireError&) {
  } catch (const storm::harness::InputError&) {
  }
  return 0;
}
