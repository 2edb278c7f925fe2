// ROS 1 messages as bags and topics carry them (ros/: storm::rosmsg): the first byte picks the
// decoder (PointCloud2, Livox CustomMsg through the shipped definition, storm_sil/Truth,
// storm_sil/Detections, a message definition's text); the rest is the message. Each either
// decodes or throws WireError; a decoded cloud also becomes a detector frame.
#include <cstdint>
#include <string>

#include "ros/clouds.hpp"
#include "ros/msg_def.hpp"
#include "ros/scan_frames.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace storm::rosio;
  if (size == 0) return 0;
  const uint8_t* msg = data + 1;
  const size_t n = size - 1;
  try {
    switch (data[0] % 5) {
      case 0: (void)make_frame(decode_pointcloud2(msg, n), nullptr); break;
      case 1: (void)make_frame(decode_livox_custom(MsgDefinitions::shipped(kLivoxCustomType), msg, n), nullptr); break;
      case 2: (void)decode_truth(msg, n); break;
      case 3: (void)decode_detections(msg, n); break;
      default: {
        const auto defs = MsgDefinitions::parse("fuzz/Msg", std::string(reinterpret_cast<const char*>(msg), n));
        (void)defs.md5();
        (void)defs.fixed_size("fuzz/Msg");
        (void)defs.full_text();
      }
    }
  } catch (const WireError&) {
  }
  return 0;
}
