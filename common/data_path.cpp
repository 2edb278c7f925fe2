#include "common/data_path.hpp"

#include <filesystem>

namespace storm::common {

std::string data_path(const std::string& rel) {
  if (std::filesystem::exists(rel)) return rel;
  return (std::filesystem::path(STORM_SOURCE_DIR) / rel).string();
}

}  // namespace storm::common
