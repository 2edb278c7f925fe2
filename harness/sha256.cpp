#include "harness/sha256.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "harness/source.hpp"

namespace storm::harness {

std::string sha256_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
  sim::Sha256 s;
  std::array<char, 1 << 16> buf;
  while (in.read(buf.data(), buf.size()) || in.gcount() > 0) s.update({buf.data(), static_cast<size_t>(in.gcount())});
  return s.hex();
}

}  // namespace storm::harness
