#pragma once
// Helpers of the libFuzzer targets (tests/fuzz/README.md): the file-based readers get the input
// written into a private temporary folder.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace storm::fuzz {

/// The target's scratch folder, /tmp/storm-fuzz-PID: removed when the fuzzer exits cleanly (its
/// -runs or -max_total_time ran out); a crash leaves it as it was.
inline const std::filesystem::path& scratch() {
  struct Dir {
    std::filesystem::path path;
    Dir() : path(std::filesystem::temp_directory_path() / ("storm-fuzz-" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    Dir(const Dir&) = delete;
    Dir& operator=(const Dir&) = delete;
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

inline void write(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// The input split at "\n----\n" into up to `n` parts (missing parts empty).
inline std::vector<std::string_view> parts(const uint8_t* data, size_t size, size_t n) {
  std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> out;
  while (out.size() + 1 < n) {
    const size_t at = all.find("\n----\n");
    if (at == std::string_view::npos) break;
    out.push_back(all.substr(0, at));
    all.remove_prefix(at + 6);
  }
  out.push_back(all);
  out.resize(n);
  return out;
}

}  // namespace storm::fuzz
