#include "common/data_path.hpp"

#include <filesystem>
#include <system_error>

namespace storm::common {

namespace fs = std::filesystem;

namespace {

// The folder of the running program (empty where /proc is not there).
fs::path program_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

bool under(const fs::path& p, const fs::path& dir) {
  const auto rel = p.lexically_normal().lexically_relative(fs::path(dir).lexically_normal());
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::string data_path(const std::string& rel) {
  if (fs::exists(rel)) return rel;
  const fs::path bin = program_dir();
  // Installed: <prefix>/bin/storm finds <prefix>/share/storm-sil/<rel>.
  const fs::path shared = bin.empty() ? fs::path() : bin.parent_path() / STORM_DATA_DIR / rel;
  if (!shared.empty() && fs::exists(shared)) return shared.string();
  // A program of the build tree (or one whose location is unknown): the source tree's file.
  if (bin.empty() || under(bin, STORM_BUILD_DIR)) return (fs::path(STORM_SOURCE_DIR) / rel).string();
  return shared.string();  // missing: the caller's error names where it was looked for
}

}  // namespace storm::common
