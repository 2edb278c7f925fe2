#include "ros/mcap_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>
#include <zstd.h>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "ros/mcap_format.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using namespace mcap_format;

namespace {

constexpr size_t kChunkTarget = 1u << 20;  // two Mid-360 scans: a seek decompresses little

// Little-endian fields into a buffer.
struct Buf {
  std::vector<uint8_t> b;
  template <typename T>
  void put(T v) {
    const size_t at = b.size();
    b.resize(at + sizeof(T));
    std::memcpy(b.data() + at, &v, sizeof(T));
  }
  void str(const std::string& s) {
    put(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const uint8_t* p, size_t n) { b.insert(b.end(), p, p + n); }
  // A record: opcode, length, content.
  void record(uint8_t op, const Buf& content) {
    put(op);
    put(static_cast<uint64_t>(content.b.size()));
    raw(content.b.data(), content.b.size());
  }
};

uint64_t ns_of(double t) { return static_cast<uint64_t>(std::max<long long>(0, std::llround(t * 1e9))); }

}  // namespace

struct McapWriter::Impl {
  fs::path file, tmp;
  std::FILE* out = nullptr;
  uint64_t written = 0;
  uint32_t data_crc = 0;
  bool done = false;
  struct Channel {
    uint16_t id;
    std::string topic;
    uint16_t schema;
    uint64_t count = 0;
  };
  std::vector<Buf> schemas;  // their records' contents, by id - 1
  std::vector<Channel> channels;
  std::vector<Buf> channel_records;
  // The open chunk.
  Buf chunk;
  uint64_t chunk_start = UINT64_MAX, chunk_end = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;  // channel -> (log time, offset)
  std::vector<Buf> chunk_indexes;
  uint64_t messages = 0, first = UINT64_MAX, last = 0;

  void emit(const Buf& b) {
    if (std::fwrite(b.b.data(), 1, b.b.size(), out) != b.b.size())
      throw common::OutputError(fmt::format("{}: cannot write: {}", file.string(), std::strerror(errno)));
    data_crc = crc32_of(b.b.data(), b.b.size(), data_crc);
    written += b.b.size();
  }
  void flush_chunk();
  void summary();
};

void McapWriter::Impl::flush_chunk() {
  if (chunk.b.empty()) return;
  std::vector<uint8_t> z(ZSTD_compressBound(chunk.b.size()));
  const size_t n = ZSTD_compress(z.data(), z.size(), chunk.b.data(), chunk.b.size(), 3);
  if (ZSTD_isError(n)) throw common::OutputError(fmt::format("{}: zstd: {}", file.string(), ZSTD_getErrorName(n)));
  Buf c;
  c.put(chunk_start), c.put(chunk_end), c.put(static_cast<uint64_t>(chunk.b.size()));
  c.put(crc32_of(chunk.b.data(), chunk.b.size()));
  c.str("zstd");
  c.put(static_cast<uint64_t>(n));
  c.raw(z.data(), n);
  Buf rec;
  rec.record(kChunk, c);
  const uint64_t chunk_at = written;
  emit(rec);
  // A MessageIndex per channel, and where each is, for the chunk's index in the summary.
  Buf offsets;
  const uint64_t index_at = written;
  for (const auto& [ch, entries] : index) {
    Buf m;
    m.put(ch);
    m.put(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) m.put(t), m.put(off);
    offsets.put(ch), offsets.put(written);
    Buf r;
    r.record(kMessageIndex, m);
    emit(r);
  }
  Buf ci;
  ci.put(chunk_start), ci.put(chunk_end), ci.put(chunk_at), ci.put(static_cast<uint64_t>(rec.b.size()));
  ci.put(static_cast<uint32_t>(offsets.b.size()));
  ci.raw(offsets.b.data(), offsets.b.size());
  ci.put(written - index_at);
  ci.str("zstd");
  ci.put(static_cast<uint64_t>(n)), ci.put(static_cast<uint64_t>(chunk.b.size()));
  chunk_indexes.push_back(std::move(ci));
  chunk.b.clear();
  index.clear();
  chunk_start = UINT64_MAX, chunk_end = 0;
}

void McapWriter::Impl::summary() {
  Buf end;
  end.put(data_crc);
  Buf rec;
  rec.record(kDataEnd, end);
  emit(rec);
  const uint64_t summary_start = written;
  uint32_t crc = 0;
  const auto group = [&](uint8_t op, const std::vector<Buf>& contents, std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>>& groups) {
    const uint64_t at = written;
    for (const auto& c : contents) {
      Buf r;
      r.record(op, c);
      crc = crc32_of(r.b.data(), r.b.size(), crc);
      emit(r);
    }
    if (!contents.empty()) groups.push_back({op, {at, written - at}});
  };
  std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>> groups;
  group(kSchema, schemas, groups);
  group(kChannel, channel_records, groups);
  Buf stats;
  stats.put(messages), stats.put(static_cast<uint16_t>(schemas.size())), stats.put(static_cast<uint32_t>(channels.size()));
  stats.put(uint32_t{0}), stats.put(uint32_t{0}), stats.put(static_cast<uint32_t>(chunk_indexes.size()));
  stats.put(messages ? first : 0), stats.put(last);
  stats.put(static_cast<uint32_t>(channels.size() * 10));
  for (const auto& c : channels) stats.put(c.id), stats.put(c.count);
  group(kStatistics, {stats}, groups);
  group(kChunkIndex, chunk_indexes, groups);
  const uint64_t offsets_start = written;
  for (const auto& [op, span] : groups) {
    Buf o;
    o.put(op), o.put(span.first), o.put(span.second);
    Buf r;
    r.record(kSummaryOffset, o);
    crc = crc32_of(r.b.data(), r.b.size(), crc);
    emit(r);
  }
  Buf footer;
  footer.put(kFooter), footer.put(uint64_t{20}), footer.put(summary_start), footer.put(offsets_start);
  crc = crc32_of(footer.b.data(), footer.b.size(), crc);
  footer.put(crc);
  emit(footer);
  Buf magic;
  magic.raw(kMagic, kMagicSize);
  emit(magic);
}

McapWriter::McapWriter(fs::path file, std::string library) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.file = std::move(file);
  w.tmp = w.file.parent_path() / ("." + w.file.filename().string() + ".tmp");
  if (!w.file.parent_path().empty()) common::ensure_writable_dir(w.file.parent_path());
  w.out = std::fopen(w.tmp.c_str(), "wb");
  if (!w.out) throw common::OutputError(fmt::format("{}: cannot write: {}", w.file.string(), std::strerror(errno)));
  Buf start;
  start.raw(kMagic, kMagicSize);
  Buf header;
  header.str("ros2");
  header.str(library);
  start.record(kHeader, header);
  w.emit(start);
}

McapWriter::~McapWriter() {
  if (impl_->out) std::fclose(impl_->out);
  if (!impl_->done) {
    std::error_code ec;
    fs::remove(impl_->tmp, ec);
  }
}

uint16_t McapWriter::channel(const std::string& topic, const std::string& ros2_type, const MsgDefinitions& defs) {
  Impl& w = *impl_;
  const auto schema_id = static_cast<uint16_t>(w.schemas.size() + 1);
  Buf s;
  s.put(schema_id), s.str(ros2_type), s.str("ros2msg"), s.str(ros2_schema_text(defs));
  const auto id = static_cast<uint16_t>(w.channels.size() + 1);
  Buf c;
  c.put(id), c.put(schema_id), c.str(topic), c.str("cdr"), c.put(uint32_t{0});
  // Inside the chunk too, so that each chunk reads on its own (as rosbag2's writer does).
  w.chunk.record(kSchema, s);
  w.chunk.record(kChannel, c);
  w.schemas.push_back(std::move(s));
  w.channel_records.push_back(std::move(c));
  w.channels.push_back({id, topic, schema_id});
  return id;
}

void McapWriter::write(uint16_t channel, double t, const std::vector<uint8_t>& cdr) {
  Impl& w = *impl_;
  const uint64_t ns = ns_of(t);
  Buf m;
  auto& ch = w.channels.at(channel - 1u);
  m.put(channel), m.put(static_cast<uint32_t>(ch.count++)), m.put(ns), m.put(ns);
  m.raw(cdr.data(), cdr.size());
  w.index[channel].push_back({ns, w.chunk.b.size()});
  w.chunk.record(kMessage, m);
  w.chunk_start = std::min(w.chunk_start, ns), w.chunk_end = std::max(w.chunk_end, ns);
  w.first = std::min(w.first, ns), w.last = std::max(w.last, ns);
  ++w.messages;
  if (w.chunk.b.size() >= kChunkTarget) w.flush_chunk();
}

void McapWriter::finish() {
  Impl& w = *impl_;
  w.flush_chunk();
  w.summary();
  const bool ok = std::fflush(w.out) == 0 && std::fclose(w.out) == 0;
  w.out = nullptr;
  if (!ok) throw common::OutputError(fmt::format("{}: cannot write: {}", w.file.string(), std::strerror(errno)));
  std::error_code ec;
  fs::rename(w.tmp, w.file, ec);
  if (ec) throw common::OutputError(fmt::format("{}: cannot rename the finished file into place: {}", w.file.string(), ec.message()));
  w.done = true;
}

void Ros2Topics::write(const std::string& topic, const std::string& type, double t, const std::vector<uint8_t>& ros1) {
  auto it = topics_.find(topic);
  if (it == topics_.end()) {
    const MsgDefinitions& defs = ros2_builtin(type);
    it = topics_.emplace(topic, Topic{w_.channel(topic, ros2_type_name(type), defs), std::make_shared<CdrTranscoder>(defs)}).first;
  }
  w_.write(it->second.channel, t, it->second.cdr->from_ros1(ros1.data(), ros1.size()));
}

}  // namespace storm::rosio
