#pragma once
// The files of a rosbag2 recording, read without ROS 2: MCAP (https://mcap.dev/spec: records, chunks
// uncompressed or zstd or lz4, their CRC32s, with or without message indexes and summary) and
// rosbag2's SQLite storage (tables topics / messages, and message_definitions where Jazzy writes
// it). Messages come out as they are stored (CDR for ROS 2); ros/message_store.hpp transcodes.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace storm::rosio {

struct Rosbag2Channel {
  std::string topic;
  std::string type;             // as recorded: "sensor_msgs/msg/PointCloud2"
  std::string encoding;         // the messages' ("cdr")
  std::string schema_encoding;  // "ros2msg", "" when the file carries no definition
  std::string schema;           // the definition's text
  uint64_t count = 0;
  uint64_t first = 0, last = 0;  // ns: log time of the first and last message
};

struct RawMessage {
  int channel = -1;        // index into channels()
  uint64_t log_time = 0;   // ns
  const uint8_t* data = nullptr;  // valid until the cursor's next call
  size_t size = 0;
};

class RawCursor {
 public:
  virtual ~RawCursor() = default;
  /// The next message of the chosen channels in log-time order; false at the end. Throws
  /// harness::InputError naming the file and the byte or row that does not read.
  virtual bool next(RawMessage& m) = 0;
};

class Rosbag2File {
 public:
  virtual ~Rosbag2File() = default;
  [[nodiscard]] const std::vector<Rosbag2Channel>& channels() const { return channels_; }
  [[nodiscard]] virtual std::unique_ptr<RawCursor> read(const std::vector<int>& channels) const = 0;
  [[nodiscard]] const std::string& file() const { return file_; }
  /// First and last log time, ns (0, 0: no messages).
  [[nodiscard]] std::pair<uint64_t, uint64_t> span() const { return span_; }
  /// Set when the file was cut short (a recorder killed): what was read, for the user.
  [[nodiscard]] const std::string& warning() const { return warning_; }

 protected:
  std::string file_;
  std::vector<Rosbag2Channel> channels_;
  std::pair<uint64_t, uint64_t> span_{0, 0};
  std::string warning_;
};

/// An MCAP file, mapped. Throws harness::InputError: not MCAP, a record or chunk that does not
/// parse, an unknown compression. A file cut short is read to its last whole chunk (warning()).
std::unique_ptr<Rosbag2File> open_mcap(const std::filesystem::path& file);
/// The same from bytes in memory (the fuzz target); `name` stands for the file in errors.
std::unique_ptr<Rosbag2File> open_mcap_bytes(const std::string& name, std::vector<uint8_t> bytes);
/// A rosbag2 SQLite file (.db3). Throws harness::InputError: not SQLite, no topics / messages table.
std::unique_ptr<Rosbag2File> open_db3(const std::filesystem::path& file);

}  // namespace storm::rosio
