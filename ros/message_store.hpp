#pragma once
// A recording's messages, whatever holds them: ROS 1 bags (rosbag), ROS 2's rosbag2 in MCAP or
// SQLite, one file or several in time order. Every message comes out in the ROS 1 wire format
// (ROS 2's CDR transcoded through its definition, ros/cdr.hpp), its topic's type named the ROS 1
// way, so one frame source (ros/recording_source.hpp) reads them all.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ros/msg_def.hpp"

namespace storm::rosio {

struct StoreTopic {
  std::string name;
  std::string type;   // ROS 1 naming: "sensor_msgs/PointCloud2"
  std::string md5;    // genmsg's sum of its definition (ROS 2: of the ROS 1 equivalent); "" if unknown
  std::shared_ptr<const MsgDefinitions> defs;  // ROS 1 form, where the recording or we know it
  uint64_t count = 0;                          // messages
  double first = 0, last = 0;                  // s: the first and last message's time
};

struct StoreMessage {
  const StoreTopic* topic = nullptr;
  double time = 0;           // s: when it was recorded (bag time, rosbag2's receive time)
  std::vector<uint8_t> bytes;  // ROS 1 wire format
};

class MessageCursor {
 public:
  virtual ~MessageCursor() = default;
  /// The next message, in time order; false at the end. Throws harness::InputError naming the
  /// file, topic and time of a message that does not read.
  virtual bool next(StoreMessage& m) = 0;
};

class MessageStore {
 public:
  virtual ~MessageStore() = default;
  /// For messages: "FILE" or "FIRST .. LAST (N bags)".
  [[nodiscard]] virtual std::string name() const = 0;
  /// What holds it, for the user: "one bag", "3 bags", "one MCAP file", ...
  [[nodiscard]] virtual std::string holder() const = 0;
  /// The file a message recorded at `time` came from, for errors.
  [[nodiscard]] virtual std::string file_of(double time) const = 0;
  [[nodiscard]] const std::map<std::string, StoreTopic>& topics() const { return topics_; }
  /// The messages of `topics`, in time order.
  [[nodiscard]] virtual std::unique_ptr<MessageCursor> read(const std::vector<std::string>& topics) const = 0;
  /// A warning for the user ("... cut short: read up to ..."), "" when none.
  [[nodiscard]] virtual std::string warning() const { return ""; }

 protected:
  std::map<std::string, StoreTopic> topics_;
};

/// Whether `path` names a ROS 2 recording: a *.mcap or *.db3 file, or a folder with metadata.yaml
/// or holding *.mcap / *.db3 files.
bool names_rosbag2(const std::filesystem::path& path);
/// The ROS 2 recording(s) at `paths` (files, or rosbag2 folders: their metadata.yaml's files, or
/// else every *.mcap / *.db3 in name order) as one store, in the order given. Throws
/// harness::InputError naming the file and what is wrong.
std::unique_ptr<MessageStore> open_rosbag2(const std::vector<std::filesystem::path>& paths);

}  // namespace storm::rosio
