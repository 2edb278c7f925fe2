// The model file's header around the LibTorch archive (models/README.md, "Model files"): no
// LibTorch here, only bytes, so a damaged file is refused before LibTorch reads any of it.
#include "models/model_file.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <fmt/format.h>

#include "models/gridnet.hpp"
#include "common/sha256.hpp"

namespace storm::models {

namespace {
constexpr const char* kFileMagic = "STORM-GRIDNET-FILE 1";
}  // namespace

std::string model_file(const std::string& config_text, std::string_view archive) {
  std::string out = fmt::format("{}\nconfig {}\narchive-bytes {}\nsha256 {}\n", kFileMagic, config_text,
                                archive.size(), common::sha256_hex(config_text + "\n" + std::string(archive)));
  out += archive;
  return out;
}

// A model file: a header (format, configuration, checksum), then the LibTorch archive with the
// weights. storm hands LibTorch only bytes whose SHA-256 matches, because LibTorch's archive reader
// is not robust against damaged input (fuzz_model crashed it inside its TorchScript parser). A
// file crafted with a correct checksum is still trusted: load only model files you trust, as with
// any PyTorch model.
CheckedFile checked_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string all;
  if (in) all.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw ModelError(fmt::format("{}: cannot read: {}", path, std::strerror(errno)));
  if (all.rfind("PK\x03\x04", 0) == 0)
    throw ModelError(fmt::format(
        "{}: a bare LibTorch archive without storm-sil's header (a model written before 2026-12-14, or by "
        "another program): not loaded; models/README.md shows how to add the header to a file you trust",
        path));
  const auto bad = [&](const std::string& what) {
    return ModelError(fmt::format("{}: not a GridNet model file (truncated or another format): {}", path, what));
  };
  // Four lines, at most 8 KB in all: the magic, "config TEXT", "archive-bytes N", "sha256 HEX".
  std::vector<std::string_view> lines;
  size_t at = 0;
  while (lines.size() < 4) {
    const size_t nl = all.find('\n', at);
    if (nl == std::string::npos || nl > 8192) break;
    lines.emplace_back(all.data() + at, nl - at);
    at = nl + 1;
  }
  if (lines.empty() || lines[0] != kFileMagic) throw bad(fmt::format("no '{}' header", kFileMagic));
  const auto value = [&](size_t i, std::string_view key) -> std::string_view {
    if (lines.size() <= i || lines[i].substr(0, key.size() + 1) != std::string(key) + " ")
      throw bad(fmt::format("a damaged header: line {} is not '{} ...'", i + 1, key));
    return lines[i].substr(key.size() + 1);
  };
  const std::string config(value(1, "config"));
  const std::string_view bytes_text = value(2, "archive-bytes"), sha = value(3, "sha256");
  uint64_t bytes = 0;
  const auto r = std::from_chars(bytes_text.data(), bytes_text.data() + bytes_text.size(), bytes);
  if (r.ec != std::errc() || r.ptr != bytes_text.data() + bytes_text.size())
    throw bad(fmt::format("a damaged header: archive-bytes '{}' is not a byte count", bytes_text.substr(0, 40)));
  const size_t have = all.size() - at;
  if (have != bytes)
    throw bad(fmt::format("the header announces {} bytes of weights, the file holds {}", bytes, have));
  std::string archive = all.substr(at);
  const std::string digest = common::sha256_hex(config + "\n" + archive);
  if (digest != sha)
    throw ModelError(fmt::format("{}: a damaged model file: its SHA-256 is {}, the header says {}", path, digest,
                                 sha.substr(0, 64)));
  return {config, std::move(archive)};
}

GridNetConfig model_config(const std::string& path) { return parse_config(checked_file(path).config, path); }

}  // namespace storm::models
