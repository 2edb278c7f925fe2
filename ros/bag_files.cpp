#include "ros/bag_files.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "harness/errors.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using harness::InputError;

bool names_bags(const fs::path& path) {
  std::error_code ec;
  if (path.extension() == ".bag" && !fs::is_directory(path, ec)) return true;  // missing too: bag_files says so
  if (fs::is_regular_file(path, ec)) return false;
  if (!fs::is_directory(path, ec) || fs::is_directory(path / "velodyne", ec)) return false;
  for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".bag") return true;
  return false;
}

std::vector<fs::path> bag_files(const fs::path& path) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file() && it->path().extension() == ".bag") out.push_back(it->path());
    std::sort(out.begin(), out.end());
  } else if (fs::exists(path, ec)) {
    out.push_back(path);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no such bag, and not a folder of *.bag files", path.string()));
  return out;
}

}  // namespace storm::rosio
