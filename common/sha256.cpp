#include "common/sha256.hpp"

#include <nettle/sha2.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

namespace storm::common {

namespace {
std::string hex(sha256_ctx& ctx) {
  std::array<uint8_t, SHA256_DIGEST_SIZE> d{};
  sha256_digest(&ctx, d.size(), d.data());
  std::string out;
  out.reserve(2 * d.size());
  for (const uint8_t b : d) out += fmt::format("{:02x}", b);
  return out;
}
}  // namespace

std::string sha256_hex(std::string_view data) {
  sha256_ctx ctx;
  sha256_init(&ctx);
  sha256_update(&ctx, data.size(), reinterpret_cast<const uint8_t*>(data.data()));
  return hex(ctx);
}

std::string sha256_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ReadError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
  sha256_ctx ctx;
  sha256_init(&ctx);
  std::array<char, 1 << 16> buf;
  while (in.read(buf.data(), buf.size()) || in.gcount() > 0)
    sha256_update(&ctx, static_cast<size_t>(in.gcount()), reinterpret_cast<const uint8_t*>(buf.data()));
  if (in.bad()) throw ReadError(fmt::format("{}: read failed", file.string()));
  return hex(ctx);
}

}  // namespace storm::common
