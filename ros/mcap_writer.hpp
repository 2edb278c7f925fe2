#pragma once
// MCAP files written (https://mcap.dev/spec), as Foxglove opens and seeks them: the ros2 profile,
// zstd chunks of about 1 MiB with their CRC32s, a MessageIndex per channel after each chunk, and
// a summary (schemas, channels, statistics, chunk indexes, summary offsets) before the footer.
// Written under a temporary name and renamed by finish(), so an .mcap that exists is whole.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ros/cdr.hpp"

namespace storm::rosio {

class McapWriter {
 public:
  explicit McapWriter(std::filesystem::path file, std::string library = "storm-sil");
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  /// A channel of CDR messages of `ros2_type` ("sensor_msgs/msg/PointCloud2") on `topic`, its
  /// schema the ROS 2 definition `defs` (ros2msg text). Returns its id.
  uint16_t channel(const std::string& topic, const std::string& ros2_type, const MsgDefinitions& defs);
  /// One message, CDR bytes, at log time `t` (s).
  void write(uint16_t channel, double t, const std::vector<uint8_t>& cdr);
  /// Flushes the last chunk, writes the summary and footer, renames the file into place.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A ROS 1 message of ours as a ROS 2 recording holds it: a channel per topic on first use, its
/// ROS 1 bytes transcoded to CDR through our ROS 2 definition of the type (ros/msg2/).
class Ros2Topics {
 public:
  explicit Ros2Topics(McapWriter& w) : w_(w) {}
  /// `type` in ROS 1 naming ("nav_msgs/Odometry").
  void write(const std::string& topic, const std::string& type, double t, const std::vector<uint8_t>& ros1);

 private:
  struct Topic {
    uint16_t channel;
    std::shared_ptr<CdrTranscoder> cdr;
  };
  McapWriter& w_;
  std::map<std::string, Topic> topics_;
};

}  // namespace storm::rosio
