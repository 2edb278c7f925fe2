#include "sim/io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace storm::sim {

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

void ensure_writable_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("cannot create folder '{}': {}", dir.string(), ec.message()));
  if (!std::filesystem::is_directory(dir))
    throw OutputError(fmt::format("'{}' exists and is not a folder", dir.string()));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError(fmt::format("folder '{}' is not writable: {}", dir.string(), std::strerror(errno)));
}

}  // namespace storm::sim
