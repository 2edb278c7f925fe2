#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>

namespace storm::common {

void write_file_atomic(const std::filesystem::path& path, std::string_view data) {
  const std::string tmp = fmt::format("{}.tmp.{}", path.string(), ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)));
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t w = ::write(fd, data.data() + done, data.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(e)));
    }
    done += static_cast<size_t>(w);
  }
  if (::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(e)));
  }
}

bool is_temporary_name(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  return at != std::string::npos && at > 0 && at + 5 < name.size() &&
         name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

size_t remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!it->is_regular_file(ec) || !is_temporary_name(name)) continue;
    if (!prefix.empty() && name.rfind(prefix + ".tmp.", 0) != 0) continue;
    stale.push_back(it->path());
  }
  size_t n = 0;
  for (const auto& p : stale) n += fs::remove(p, ec);
  return n;
}

void ensure_writable_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("cannot create folder '{}': {}", dir.string(), ec.message()));
  if (!std::filesystem::is_directory(dir))
    throw OutputError(fmt::format("'{}' exists and is not a folder", dir.string()));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError(fmt::format("folder '{}' is not writable: {}", dir.string(), std::strerror(errno)));
}

}  // namespace storm::common
