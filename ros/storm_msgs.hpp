#pragma once
// Our own topics, read and written without ROS: ground truth (storm_sil/Truth on /storm/truth,
// what storm replay scores a bag against) and a detector's objects (storm_sil/Detections, what
// storm_node publishes and storm run --out writes). Their definitions are ros/msg/storm_sil/.
#include <cstdint>
#include <string>
#include <vector>

#include "detector/tracker.hpp"
#include "harness/source.hpp"

namespace storm::rosio {

inline constexpr const char* kTruthType = "storm_sil/Truth";
inline constexpr const char* kDetectionsType = "storm_sil/Detections";
inline constexpr const char* kLivoxCustomType = "livox_ros_driver2/CustomMsg";

struct TruthMessage {
  double stamp = 0;  // the scan's stamp
  std::string frame_id = "world";
  double scan_start = 0, scan_end = 0;  // s, exact
  detector::Pose sensor = detector::Pose::Identity();  // the true sensor pose
  std::vector<harness::TruthObject> objects;
  std::vector<std::string> names;  // per object
};

struct DetectionsMessage {
  double stamp = 0;
  std::string frame_id = "world";
  std::string detector;
  std::vector<detector::Track> tracks;
};

std::vector<uint8_t> encode_truth(const TruthMessage& m, uint32_t seq);
/// Throws WireError (cut short, trailing bytes, a non-finite number).
TruthMessage decode_truth(const uint8_t* data, size_t size);
std::vector<uint8_t> encode_detections(const DetectionsMessage& m, uint32_t seq);
DetectionsMessage decode_detections(const uint8_t* data, size_t size);

}  // namespace storm::rosio
