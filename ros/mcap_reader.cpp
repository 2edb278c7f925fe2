// MCAP files read: the data section walked record by record (a file cut short stops at the last
// whole record), chunks located, their messages indexed from the MessageIndex records that follow
// them or, where a writer left those out, by decompressing the chunk once; schemas and channels
// from wherever they are (inside chunks, the data section or the summary).
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <set>

#include <fmt/format.h>
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include "harness/errors.hpp"
#include "ros/mcap_format.hpp"
#include "ros/rosbag2_files.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using harness::InputError;
using namespace mcap_format;

namespace {

// The file's bytes: mapped, or owned (from memory).
struct Bytes {
  std::vector<uint8_t> owned;
  const uint8_t* data = nullptr;
  size_t size = 0;
  void* map = nullptr;
  Bytes() = default;
  Bytes(const Bytes&) = delete;
  Bytes& operator=(const Bytes&) = delete;
  ~Bytes() {
    if (map) munmap(map, size);
  }
};

struct Chunk {
  uint64_t at = 0;  // the chunk record's offset in the file
  uint64_t start = 0, end = 0, uncompressed = 0;
  uint32_t crc = 0;
  std::string compression;
  const uint8_t* records = nullptr;
  uint64_t compressed = 0;
  bool indexed = false;
};

struct Entry {
  uint64_t log_time;
  int32_t chunk;    // -1: a message record in the data section
  uint64_t offset;  // of its record, in the chunk's records or the file
  uint16_t channel_id;
};

class McapFile;

class McapCursor final : public RawCursor {
 public:
  McapCursor(const McapFile& f, std::vector<Entry> entries) : f_(f), entries_(std::move(entries)) {}
  bool next(RawMessage& m) override;

 private:
  const McapFile& f_;
  std::vector<Entry> entries_;
  size_t next_ = 0;
  int32_t cached_ = -2;
  std::vector<uint8_t> chunk_;
};

class McapFile final : public Rosbag2File {
 public:
  McapFile(std::string name, std::unique_ptr<Bytes> bytes) : bytes_(std::move(bytes)) {
    file_ = std::move(name);
    walk();
  }
  [[nodiscard]] std::unique_ptr<RawCursor> read(const std::vector<int>& channels) const override {
    std::set<uint16_t> ids;
    for (int c : channels) ids.insert(channel_ids_.at(static_cast<size_t>(c)));
    std::vector<Entry> e;
    for (const auto& x : entries_)
      if (ids.count(x.channel_id)) e.push_back(x);
    return std::make_unique<McapCursor>(*this, std::move(e));
  }
  /// A chunk's records, decompressed and checked against its CRC.
  void decompress(int32_t chunk, std::vector<uint8_t>& out) const;
  /// The message record at `offset` of `records`.
  void message_at(const uint8_t* records, size_t size, uint64_t offset, RawMessage& m, const std::string& where) const;
  [[nodiscard]] const uint8_t* data() const { return bytes_->data; }
  [[nodiscard]] size_t size() const { return bytes_->size; }
  [[nodiscard]] int channel_index(uint16_t id) const { return channel_index_.at(id); }

 private:
  void walk();
  void record(uint8_t op, const uint8_t* p, uint64_t len, uint64_t at, int32_t& last_chunk);
  void inner_records(int32_t chunk);
  void add_schema(Reader& r);
  void add_channel(Reader& r, const std::string& where);
  std::unique_ptr<Bytes> bytes_;
  std::vector<Chunk> chunks_;
  std::vector<Entry> entries_;
  struct Schema {
    std::string name, encoding, data;
  };
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, int> channel_index_;  // channel id -> channels_ index
  std::vector<uint16_t> channel_ids_;      // channels_ index -> id
  std::map<uint16_t, uint16_t> channel_schema_;
};

void McapFile::add_schema(Reader& r) {
  const uint16_t id = r.u16();
  Schema s;
  s.name = r.string();
  s.encoding = r.string();
  s.data = r.string();  // bytes, u32-prefixed like a string
  if (id != 0) schemas_.emplace(id, std::move(s));
}

void McapFile::add_channel(Reader& r, const std::string& where) {
  const uint16_t id = r.u16();
  const uint16_t schema = r.u16();
  Rosbag2Channel c;
  c.topic = r.string();
  c.encoding = r.string();
  if (channel_index_.count(id)) return;  // the summary repeats the data section's
  if (schema != 0 && !schemas_.count(schema))
    throw InputError(fmt::format("{}: {}: channel {} ({}) names schema {}, which comes nowhere before it", file_,
                                 where, id, c.topic, schema));
  if (schema != 0) {
    const Schema& s = schemas_.at(schema);
    c.type = s.name;
    c.schema_encoding = s.encoding;
    c.schema = s.data;
  }
  channel_index_[id] = static_cast<int>(channels_.size());
  channel_ids_.push_back(id);
  channels_.push_back(std::move(c));
}

void McapFile::record(uint8_t op, const uint8_t* p, uint64_t len, uint64_t at, int32_t& last_chunk) {
  Reader r(p, len, fmt::format("{}: the {} record at byte {}", file_, op_name(op), at));
  switch (op) {
    case kSchema: add_schema(r); break;
    case kChannel: add_channel(r, fmt::format("byte {}", at)); break;
    case kMessage: {
      const uint16_t channel = r.u16();
      r.u32();
      entries_.push_back({r.u64(), -1, at, channel});
      break;
    }
    case kChunk: {
      Chunk c;
      c.at = at;
      c.start = r.u64(), c.end = r.u64(), c.uncompressed = r.u64();
      c.crc = r.u32();
      c.compression = r.string();
      c.compressed = r.u64();
      c.records = r.bytes(c.compressed);
      chunks_.push_back(std::move(c));
      last_chunk = static_cast<int32_t>(chunks_.size() - 1);
      break;
    }
    case kMessageIndex: {
      if (last_chunk < 0) break;
      const uint16_t channel = r.u16();
      const uint32_t n = r.u32();
      if (n % 16 || n > r.left()) r.fail("its entries' length");
      for (uint32_t k = 0; k < n / 16; ++k) {
        const uint64_t t = r.u64();
        entries_.push_back({t, last_chunk, r.u64(), channel});
      }
      chunks_[static_cast<size_t>(last_chunk)].indexed = true;
      break;
    }
    default: break;  // header, attachments, metadata, statistics, the summary's indexes: not needed
  }
}

void McapFile::walk() {
  const uint8_t* d = bytes_->data;
  const size_t n = bytes_->size;
  if (n < kMagicSize || std::memcmp(d, kMagic, kMagicSize) != 0)
    throw InputError(fmt::format("{}: not an MCAP file (it does not start with the MCAP magic bytes)", file_));
  size_t pos = kMagicSize;
  int32_t last_chunk = -1;
  bool footer = false;
  while (pos < n) {
    if (n - pos < 9) break;
    const uint8_t op = d[pos];
    uint64_t len = 0;
    std::memcpy(&len, d + pos + 1, 8);
    if (len > n - pos - 9) break;  // cut short inside this record
    if (op == kFooter) {
      footer = true;
      break;
    }
    if (op == kChunk) last_chunk = -1;
    record(op, d + pos + 9, len, pos, last_chunk);
    if (op != kChunk && op != kMessageIndex) last_chunk = -1;
    pos += 9 + len;
  }
  if (!footer)
    warning_ = fmt::format("{}: cut short at byte {} of {} (no footer: a recorder killed?); read up to its last whole "
                           "record ({} chunks)", file_, pos, n, chunks_.size());
  // Chunks without message indexes, and channels defined only inside indexed chunks, are read from
  // the chunks themselves.
  std::set<int32_t> to_read;
  for (size_t c = 0; c < chunks_.size(); ++c)
    if (!chunks_[c].indexed) to_read.insert(static_cast<int32_t>(c));
  for (const auto& e : entries_)
    if (e.chunk >= 0 && !channel_index_.count(e.channel_id)) to_read.insert(e.chunk);
  for (int32_t c : to_read) inner_records(c);
  for (const auto& e : entries_)
    if (!channel_index_.count(e.channel_id))
      throw InputError(fmt::format("{}: a message on channel {}, which no Channel record defines", file_, e.channel_id));
  std::stable_sort(entries_.begin(), entries_.end(),
                   [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; });
  for (const auto& e : entries_) {
    Rosbag2Channel& c = channels_[static_cast<size_t>(channel_index_.at(e.channel_id))];
    if (c.count++ == 0) c.first = e.log_time;
    c.last = e.log_time;
  }
  if (!entries_.empty()) span_ = {entries_.front().log_time, entries_.back().log_time};
}

void McapFile::inner_records(int32_t chunk) {
  std::vector<uint8_t> buf;
  decompress(chunk, buf);
  const Chunk& c = chunks_[static_cast<size_t>(chunk)];
  const bool index = !c.indexed;
  std::vector<Entry> found;
  for (size_t pos = 0; pos < buf.size();) {
    const std::string where = fmt::format("byte {} of the chunk at byte {}", pos, c.at);
    if (buf.size() - pos < 9) throw InputError(fmt::format("{}: {}: a record cut short", file_, where));
    const uint8_t op = buf[pos];
    uint64_t len = 0;
    std::memcpy(&len, buf.data() + pos + 1, 8);
    if (len > buf.size() - pos - 9) throw InputError(fmt::format("{}: {}: a record runs past the chunk's end", file_, where));
    Reader r(buf.data() + pos + 9, len, fmt::format("{}: the {} record at {}", file_, op_name(op), where));
    if (op == kSchema) add_schema(r);
    if (op == kChannel) add_channel(r, where);
    if (op == kMessage && index) {
      const uint16_t channel = r.u16();
      r.u32();
      found.push_back({r.u64(), chunk, pos, channel});
    }
    pos += 9 + len;
  }
  entries_.insert(entries_.end(), found.begin(), found.end());
}

void McapFile::decompress(int32_t chunk, std::vector<uint8_t>& out) const {
  const Chunk& c = chunks_[static_cast<size_t>(chunk)];
  const auto fail = [&](const std::string& why) {
    return InputError(fmt::format("{}: the chunk at byte {} ({}): {}", file_, c.at,
                                  c.compression.empty() ? "uncompressed" : c.compression, why));
  };
  if (c.uncompressed > (uint64_t{1} << 30)) throw fail(fmt::format("{} bytes uncompressed, over 1 GiB", c.uncompressed));
  if (c.compression.empty()) {
    if (c.compressed != c.uncompressed) throw fail("its sizes differ, but it is not compressed");
    out.assign(c.records, c.records + c.compressed);
  } else if (c.compression == "zstd") {
    const unsigned long long stated = ZSTD_getFrameContentSize(c.records, c.compressed);
    if (stated == ZSTD_CONTENTSIZE_ERROR) throw fail("not a zstd frame");
    if (stated != ZSTD_CONTENTSIZE_UNKNOWN && stated != c.uncompressed)
      throw fail(fmt::format("zstd says {} bytes, the chunk {}", stated, c.uncompressed));
    out.resize(c.uncompressed);
    const size_t got = ZSTD_decompress(out.data(), out.size(), c.records, c.compressed);
    if (ZSTD_isError(got)) throw fail(fmt::format("zstd: {}", ZSTD_getErrorName(got)));
    if (got != c.uncompressed) throw fail(fmt::format("{} bytes decompressed, the chunk says {}", got, c.uncompressed));
  } else if (c.compression == "lz4") {
    if (c.uncompressed > c.compressed * 256 + 1024) throw fail("more than LZ4 can expand to");
    out.resize(c.uncompressed);
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw fail("lz4: no context");
    size_t in_at = 0, out_at = 0, ret = 1;
    while (ret != 0 && in_at < c.compressed && out_at <= out.size()) {
      size_t in_n = c.compressed - in_at, out_n = out.size() - out_at;
      ret = LZ4F_decompress(ctx, out.data() + out_at, &out_n, c.records + in_at, &in_n, nullptr);
      if (LZ4F_isError(ret)) break;
      if (in_n == 0 && out_n == 0) break;
      in_at += in_n, out_at += out_n;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(ret)) throw fail(fmt::format("lz4: {}", LZ4F_getErrorName(ret)));
    if (out_at != c.uncompressed) throw fail(fmt::format("{} bytes decompressed, the chunk says {}", out_at, c.uncompressed));
  } else {
    throw fail("unknown compression (allowed: none, zstd, lz4)");
  }
  if (c.crc != 0) {
    const uint32_t crc = crc32_of(out.data(), out.size());
    if (crc != c.crc) throw fail(fmt::format("CRC mismatch: the records' CRC32 is {:08x}, the chunk says {:08x}", crc, c.crc));
  }
}

void McapFile::message_at(const uint8_t* records, size_t size, uint64_t offset, RawMessage& m,
                          const std::string& where) const {
  if (offset > size || size - offset < 9 || records[offset] != kMessage)
    throw InputError(fmt::format("{}: {}: a message index points at byte {}, which holds no message record", file_,
                                 where, offset));
  uint64_t len = 0;
  std::memcpy(&len, records + offset + 1, 8);
  if (len > size - offset - 9 || len < 22)
    throw InputError(fmt::format("{}: {}: the message record at byte {} runs past its end", file_, where, offset));
  const uint8_t* p = records + offset + 9;
  uint16_t channel = 0;
  std::memcpy(&channel, p, 2);
  std::memcpy(&m.log_time, p + 6, 8);
  if (!channel_index_.count(channel))
    throw InputError(fmt::format("{}: {}: a message on channel {}, which no Channel record defines", file_, where, channel));
  m.channel = channel_index_.at(channel);
  m.data = p + 22;
  m.size = len - 22;
}

bool McapCursor::next(RawMessage& m) {
  if (next_ >= entries_.size()) return false;
  const Entry& e = entries_[next_++];
  if (e.chunk < 0) {
    f_.message_at(f_.data(), f_.size(), e.offset, m, "the data section");
    return true;
  }
  if (e.chunk != cached_) {
    f_.decompress(e.chunk, chunk_);
    cached_ = e.chunk;
  }
  f_.message_at(chunk_.data(), chunk_.size(), e.offset, m, fmt::format("chunk {}", e.chunk));
  return true;
}

}  // namespace

std::unique_ptr<Rosbag2File> open_mcap_bytes(const std::string& name, std::vector<uint8_t> bytes) {
  auto b = std::make_unique<Bytes>();
  b->owned = std::move(bytes);
  b->data = b->owned.data();
  b->size = b->owned.size();
  return std::make_unique<McapFile>(name, std::move(b));
}

std::unique_ptr<Rosbag2File> open_mcap(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open ({})", file.string(), std::strerror(errno)));
  struct stat st{};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(fmt::format("{}: not a regular file", file.string()));
  }
  auto b = std::make_unique<Bytes>();
  b->size = static_cast<size_t>(st.st_size);
  if (b->size > 0) {
    b->map = mmap(nullptr, b->size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (b->map == MAP_FAILED) {
      b->map = nullptr;
      ::close(fd);
      throw InputError(fmt::format("{}: cannot map ({})", file.string(), std::strerror(errno)));
    }
    b->data = static_cast<const uint8_t*>(b->map);
  }
  ::close(fd);
  return std::make_unique<McapFile>(file.string(), std::move(b));
}

}  // namespace storm::rosio

namespace storm::rosio::mcap_format {

uint32_t crc32_of(const uint8_t* data, size_t size, uint32_t crc) {
  uLong c = crc;
  for (size_t at = 0; at < size;) {
    const size_t n = std::min<size_t>(size - at, 1u << 30);
    c = crc32(c, data + at, static_cast<uInt>(n));
    at += n;
  }
  return static_cast<uint32_t>(c);
}

}  // namespace storm::rosio::mcap_format
