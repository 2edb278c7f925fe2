// ROS 2 recordings as one message store: rosbag2 folders (metadata.yaml names the files), single
// .mcap or .db3 files, or several in time order; each topic's definition from the file (MCAP
// schema, Jazzy's message_definitions) or ours (ros/msg2/), its CDR messages transcoded to ROS 1.
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include <fmt/format.h>

#include "harness/errors.hpp"
#include "ros/cdr.hpp"
#include "ros/message_store.hpp"
#include "ros/rosbag2_files.hpp"
#include "ros/wire.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using harness::InputError;

namespace {

bool is_rosbag2_file(const fs::path& p) { return p.extension() == ".mcap" || p.extension() == ".db3"; }

// The files of a rosbag2 folder: metadata.yaml's relative_file_paths, else its *.mcap / *.db3.
std::vector<fs::path> folder_files(const fs::path& dir) {
  std::vector<fs::path> out;
  const fs::path meta = dir / "metadata.yaml";
  std::error_code ec;
  if (fs::exists(meta, ec)) {
    try {
      const YAML::Node info = YAML::LoadFile(meta.string())["rosbag2_bagfile_information"];
      if (!info || !info["relative_file_paths"] || !info["relative_file_paths"].IsSequence())
        throw InputError(fmt::format("{}: no rosbag2_bagfile_information.relative_file_paths", meta.string()));
      for (const auto& f : info["relative_file_paths"]) out.push_back(dir / f.as<std::string>());
    } catch (const YAML::Exception& e) {
      throw InputError(fmt::format("{}: line {}: {}", meta.string(), e.mark.line + 1, e.msg));
    }
    for (const auto& f : out)
      if (!fs::exists(f, ec))
        throw InputError(fmt::format("{}: names {}, which is not there", meta.string(), f.filename().string()));
  } else {
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file() && is_rosbag2_file(it->path())) out.push_back(it->path());
    std::sort(out.begin(), out.end());
  }
  if (out.empty()) throw InputError(fmt::format("{}: a folder with no metadata.yaml and no .mcap or .db3 files", dir.string()));
  return out;
}

struct Topic2 {
  std::shared_ptr<CdrTranscoder> cdr;
  std::string encoding;
  std::string error;  // why this topic cannot be read, "" when it can
};

class Rosbag2Store;

class Rosbag2Cursor final : public MessageCursor {
 public:
  Rosbag2Cursor(const Rosbag2Store& s, std::vector<std::string> topics) : s_(s), topics_(std::move(topics)) {}
  bool next(StoreMessage& m) override;

 private:
  bool open_next_file();
  const Rosbag2Store& s_;
  std::vector<std::string> topics_;
  size_t file_ = 0;
  std::unique_ptr<RawCursor> raw_;
  std::vector<const StoreTopic*> by_channel_;
};

class Rosbag2Store final : public MessageStore {
 public:
  explicit Rosbag2Store(std::vector<std::unique_ptr<Rosbag2File>> files) : files_(std::move(files)) {
    for (const auto& f : files_)
      for (const auto& c : f->channels()) add(*f, c);
  }
  [[nodiscard]] std::string name() const override {
    return files_.size() == 1 ? files_.front()->file()
                              : fmt::format("{} .. {} ({} files)", files_.front()->file(), files_.back()->file(), files_.size());
  }
  [[nodiscard]] std::string holder() const override {
    if (files_.size() > 1) return fmt::format("{} files", files_.size());
    return fs::path(files_.front()->file()).extension() == ".db3" ? "one SQLite file" : "one MCAP file";
  }
  [[nodiscard]] std::string file_of(double time) const override {
    for (const auto& f : files_)
      if (time * 1e9 >= static_cast<double>(f->span().first) - 1 && time * 1e9 <= static_cast<double>(f->span().second) + 1)
        return f->file();
    return files_.front()->file();
  }
  [[nodiscard]] std::unique_ptr<MessageCursor> read(const std::vector<std::string>& topics) const override {
    for (const auto& t : topics)
      if (const auto it = extra_.find(t); it != extra_.end() && !it->second.error.empty())
        throw InputError(fmt::format("{}: topic {}: {}", name(), t, it->second.error));
    return std::make_unique<Rosbag2Cursor>(*this, topics);
  }
  [[nodiscard]] std::string warning() const override {
    std::string w;
    for (const auto& f : files_)
      if (!f->warning().empty()) w += (w.empty() ? "" : "\n") + f->warning();
    return w;
  }
  [[nodiscard]] const std::vector<std::unique_ptr<Rosbag2File>>& files() const { return files_; }
  [[nodiscard]] const Topic2& extra(const std::string& topic) const { return extra_.at(topic); }

 private:
  void add(const Rosbag2File& f, const Rosbag2Channel& c);
  std::vector<std::unique_ptr<Rosbag2File>> files_;
  std::map<std::string, Topic2> extra_;
};

void Rosbag2Store::add(const Rosbag2File& f, const Rosbag2Channel& c) {
  const std::string type = c.type.empty() ? "(no schema)" : ros1_type_name(c.type);
  if (const auto it = topics_.find(c.topic); it != topics_.end()) {
    if (it->second.type != type)
      throw InputError(fmt::format("{}: topic {} carries both {} and {}", f.file(), c.topic, ros2_type_name(it->second.type),
                                   c.type));
    if (c.count && it->second.count == 0) it->second.first = static_cast<double>(c.first) * 1e-9;
    if (c.count) it->second.last = static_cast<double>(c.last) * 1e-9;
    it->second.count += c.count;
    return;
  }
  StoreTopic t;
  t.name = c.topic, t.type = type, t.count = c.count;
  t.first = static_cast<double>(c.first) * 1e-9, t.last = static_cast<double>(c.last) * 1e-9;
  Topic2 x;
  x.encoding = c.encoding;
  try {
    if (c.encoding != "cdr")
      throw WireError(fmt::format("message encoding '{}' (allowed: cdr)", c.encoding));
    if (!c.schema_encoding.empty() && c.schema_encoding != "ros2msg")
      throw WireError(fmt::format("schema encoding '{}' (allowed: ros2msg)", c.schema_encoding));
    if (c.type.empty()) throw WireError("the channel has no schema, so no type: nothing to decode it by");
    const MsgDefinitions ros2 = c.schema.empty() ? ros2_builtin(c.type) : parse_ros2_definition(c.type, c.schema);
    x.cdr = std::make_shared<CdrTranscoder>(ros2);
    auto ros1 = std::make_shared<MsgDefinitions>(ros1_equivalent(ros2));
    t.md5 = ros1->md5();
    t.defs = std::move(ros1);
  } catch (const WireError& e) {
    x.error = e.what();
  }
  topics_.emplace(c.topic, std::move(t));
  extra_.emplace(c.topic, std::move(x));
}

bool Rosbag2Cursor::open_next_file() {
  while (file_ < s_.files().size()) {
    const Rosbag2File& f = *s_.files()[file_++];
    std::vector<int> channels;
    by_channel_.assign(f.channels().size(), nullptr);
    for (size_t c = 0; c < f.channels().size(); ++c)
      if (std::find(topics_.begin(), topics_.end(), f.channels()[c].topic) != topics_.end()) {
        channels.push_back(static_cast<int>(c));
        by_channel_[c] = &s_.topics().at(f.channels()[c].topic);
      }
    if (channels.empty()) continue;
    raw_ = f.read(channels);
    return true;
  }
  return false;
}

bool Rosbag2Cursor::next(StoreMessage& m) {
  RawMessage raw;
  while (!raw_ || !raw_->next(raw)) {
    raw_.reset();
    if (!open_next_file()) return false;
  }
  m.topic = by_channel_.at(static_cast<size_t>(raw.channel));
  m.time = static_cast<double>(raw.log_time) * 1e-9;
  try {
    m.bytes = s_.extra(m.topic->name).cdr->to_ros1(raw.data, raw.size);
  } catch (const WireError& e) {
    throw InputError(fmt::format("{}: topic {}, message at {:.6f} s: {}", s_.files()[file_ - 1]->file(), m.topic->name,
                                 m.time, e.what()));
  }
  return true;
}

}  // namespace

bool names_rosbag2(const fs::path& path) {
  std::error_code ec;
  if (is_rosbag2_file(path) && !fs::is_directory(path, ec)) return true;  // missing too: open says so
  if (!fs::is_directory(path, ec)) return false;
  if (fs::exists(path / "metadata.yaml", ec)) return true;
  for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
    if (is_rosbag2_file(it->path())) return true;
  return false;
}

std::unique_ptr<MessageStore> open_rosbag2(const std::vector<fs::path>& paths) {
  std::vector<std::unique_ptr<Rosbag2File>> files;
  std::error_code ec;
  for (const auto& p : paths) {
    const std::vector<fs::path> each = fs::is_directory(p, ec) ? folder_files(p) : std::vector<fs::path>{p};
    for (const auto& f : each) {
      if (!fs::exists(f, ec)) throw InputError(fmt::format("{}: no such file", f.string()));
      if (f.extension() == ".mcap")
        files.push_back(open_mcap(f));
      else if (f.extension() == ".db3")
        files.push_back(open_db3(f));
      else
        throw InputError(fmt::format("{}: not a rosbag2 file (allowed: .mcap, .db3, or a folder with metadata.yaml)", f.string()));
    }
  }
  if (files.empty()) throw InputError("no ROS 2 recording named");
  return std::make_unique<Rosbag2Store>(std::move(files));
}

}  // namespace storm::rosio
