// rosbag2's SQLite storage read through libsqlite3: topics (id, name, type, serialization_format),
// messages (topic_id, timestamp in ns, data), and, where Jazzy and later write it,
// message_definitions (topic_type, encoding, encoded_message_definition).
#include <sqlite3.h>

#include <map>
#include <set>

#include <fmt/format.h>

#include "harness/errors.hpp"
#include "ros/rosbag2_files.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using harness::InputError;

namespace {

struct Db {
  sqlite3* db = nullptr;
  std::string file;
  ~Db() { sqlite3_close(db); }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: {} ({})", file, what, db ? sqlite3_errmsg(db) : "no database"));
  }
};

class Statement {
 public:
  Statement(const Db& db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db.db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      db.fail(fmt::format("not a rosbag2 SQLite bag: '{}' does not run", sql));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    db_.fail("a row does not read");
  }
  [[nodiscard]] int64_t i64(int col) const { return sqlite3_column_int64(s_, col); }
  [[nodiscard]] std::string text(int col) const {
    const auto* t = sqlite3_column_text(s_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  [[nodiscard]] const uint8_t* blob(int col, size_t& n) const {
    const void* p = sqlite3_column_blob(s_, col);
    n = static_cast<size_t>(sqlite3_column_bytes(s_, col));
    return static_cast<const uint8_t*>(p);
  }

 private:
  const Db& db_;
  sqlite3_stmt* s_ = nullptr;
};

class Db3File;

class Db3Cursor final : public RawCursor {
 public:
  Db3Cursor(const Db& db, const std::string& sql, std::map<int64_t, int> channel_of)
      : s_(db, sql), channel_of_(std::move(channel_of)) {}
  bool next(RawMessage& m) override {
    if (!s_.step()) return false;
    m.channel = channel_of_.at(s_.i64(0));
    m.log_time = static_cast<uint64_t>(s_.i64(1));
    m.data = s_.blob(2, m.size);
    return true;
  }

 private:
  Statement s_;
  std::map<int64_t, int> channel_of_;
};

class Db3File final : public Rosbag2File {
 public:
  explicit Db3File(const fs::path& path) {
    file_ = path.string();
    db_.file = file_;
    if (sqlite3_open_v2(file_.c_str(), &db_.db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) db_.fail("cannot open");
    std::set<std::string> tables;
    {
      Statement s(db_, "SELECT name FROM sqlite_master WHERE type = 'table'");
      while (s.step()) tables.insert(s.text(0));
    }
    if (!tables.count("topics") || !tables.count("messages"))
      throw InputError(fmt::format("{}: not a rosbag2 SQLite bag (no topics and messages tables)", file_));
    std::map<std::string, std::pair<std::string, std::string>> definitions;  // type -> encoding, text
    if (tables.count("message_definitions")) {
      Statement s(db_, "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions");
      while (s.step()) definitions[s.text(0)] = {s.text(1), s.text(2)};
    }
    Statement s(db_, "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    while (s.step()) {
      Rosbag2Channel c;
      c.topic = s.text(1), c.type = s.text(2), c.encoding = s.text(3);
      if (const auto it = definitions.find(c.type); it != definitions.end() && it->second.first == "ros2msg")
        c.schema_encoding = it->second.first, c.schema = it->second.second;
      channel_of_[s.i64(0)] = static_cast<int>(channels_.size());
      channels_.push_back(std::move(c));
    }
    Statement counts(db_, "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id");
    bool any = false;
    while (counts.step()) {
      const auto it = channel_of_.find(counts.i64(0));
      if (it == channel_of_.end())
        throw InputError(fmt::format("{}: messages of topic id {}, which the topics table does not hold", file_, counts.i64(0)));
      Rosbag2Channel& c = channels_[static_cast<size_t>(it->second)];
      c.count = static_cast<uint64_t>(counts.i64(1));
      const auto a = static_cast<uint64_t>(counts.i64(2)), b = static_cast<uint64_t>(counts.i64(3));
      c.first = a, c.last = b;
      span_ = any ? std::pair{std::min(span_.first, a), std::max(span_.second, b)} : std::pair{a, b};
      any = true;
    }
  }
  [[nodiscard]] std::unique_ptr<RawCursor> read(const std::vector<int>& channels) const override {
    std::string ids;
    std::map<int64_t, int> of;
    for (const auto& [id, index] : channel_of_)
      for (int c : channels)
        if (c == index) {
          ids += (ids.empty() ? "" : ",") + std::to_string(id);
          of[id] = index;
        }
    return std::make_unique<Db3Cursor>(
        db_, fmt::format("SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN ({}) ORDER BY timestamp, id", ids),
        std::move(of));
  }

 private:
  Db db_;
  std::map<int64_t, int> channel_of_;  // topics.id -> channels_ index
};

}  // namespace

std::unique_ptr<Rosbag2File> open_db3(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(fmt::format("{}: no such file", file.string()));
  return std::make_unique<Db3File>(file);
}

}  // namespace storm::rosio
