#pragma once
// PCD files (Point Cloud Library's format) through PCL's own reader and writer: what storm
// simulate --format pcd writes and storm replay reads, and what PCL's tools and ROS's pcl_ros write
// (DATA ascii, binary or binary_compressed). PCL stays inside pcd.cpp (its headers compile slowly);
// this header has none of it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace storm::common {

/// One point as a recording holds it: the sensor frame at the point's own firing time.
struct PcdPoint {
  float x = 0, y = 0, z = 0;
  float intensity = 0;  // 0..255
  float t = 0;          // s since the scan's first firing
  uint32_t label = 0;   // ground truth where the file has it: 0 static, else the actor id
};

enum class PcdData { binary, binary_compressed };

/// A PCD v0.7 file's bytes with FIELDS x y z intensity t label (float32 x 5, uint32), written by
/// PCL's PCDWriter. A cloud without points is written as DATA binary (PCL compresses no empty data).
std::string encode_pcd(const std::vector<PcdPoint>& points, PcdData data = PcdData::binary);

/// A PCD file's points: x y z (float32) required, intensity and t (float32) and label (uint32)
/// read when present, other fields skipped; DATA ascii, binary or binary_compressed. The header and
/// the data's size are checked before PCL's PCDReader decodes the body, so that a damaged file is
/// an error naming the file (and line) and never a read past the data or an allocation its size
/// cannot back. Throws ReadError (common/errors.hpp) with that message.
std::vector<PcdPoint> read_pcd(const std::filesystem::path& file);

}  // namespace storm::common
