#pragma once
// MCAP's framing (https://mcap.dev/spec), shared by the reader and the writer: the magic, the
// opcodes, little-endian fields read with bounds checks, and the CRC32 it uses (zlib's).
#include <cstdint>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "harness/errors.hpp"

namespace storm::rosio::mcap_format {

inline constexpr uint8_t kMagic[] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr size_t kMagicSize = sizeof(kMagic);
enum : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A, kStatistics = 0x0B,
  kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F
};

inline const char* op_name(uint8_t op) {
  static const char* names[] = {"unknown", "Header", "Footer", "Schema", "Channel", "Message", "Chunk",
                                "MessageIndex", "ChunkIndex", "Attachment", "AttachmentIndex", "Statistics",
                                "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  return op < 16 ? names[op] : "unknown";
}

uint32_t crc32_of(const uint8_t* data, size_t size, uint32_t crc = 0);

/// A record's fields, in order; any read past its end throws harness::InputError naming `where`.
class Reader {
 public:
  Reader(const uint8_t* p, uint64_t n, std::string where) : p_(p), n_(n), where_(std::move(where)) {}
  uint16_t u16() { return get<uint16_t>(); }
  uint32_t u32() { return get<uint32_t>(); }
  uint64_t u64() { return get<uint64_t>(); }
  std::string string() {
    const uint32_t len = u32();
    return {reinterpret_cast<const char*>(bytes(len)), len};
  }
  const uint8_t* bytes(uint64_t len) {
    if (len > n_ - at_) fail("a field");
    const uint8_t* p = p_ + at_;
    at_ += len;
    return p;
  }
  [[nodiscard]] uint64_t left() const { return n_ - at_; }
  [[noreturn]] void fail(const char* what) const {
    throw harness::InputError(fmt::format("{}: {} runs past the record's end ({} bytes)", where_, what, n_));
  }

 private:
  template <typename T>
  T get() {
    T v;
    std::memcpy(&v, bytes(sizeof(T)), sizeof(T));
    return v;
  }
  const uint8_t* p_;
  uint64_t n_;
  uint64_t at_ = 0;
  std::string where_;
};

}  // namespace storm::rosio::mcap_format
