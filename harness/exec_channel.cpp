#include "harness/exec_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include <fmt/format.h>

extern char** environ;

namespace storm::harness {

/// Printable excerpt of what a client wrote, for error messages.
std::string excerpt(std::string_view s, size_t max) {
  std::string out;
  for (const char c : s.substr(0, max)) {
    if (c >= 32 && c < 127)
      out += c;
    else
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
  }
  if (s.size() > max) out += "...";
  return out;
}

ExecChannel::ExecChannel(std::string name, ExecSpec spec, std::function<std::string()> where)
    : name_(std::move(name)), spec_(std::move(spec)), where_(std::move(where)) {
  ::signal(SIGPIPE, SIG_IGN);  // a client that died makes write() fail with EPIPE instead
}

ExecChannel::~ExecChannel() { stop(); }

void ExecChannel::start() {
  int to_child[2], from_child[2];
  if (pipe2(to_child, O_CLOEXEC) != 0) throw ExternalError(fmt::format("{}: pipe: {}", name_, strerror(errno)));
  if (pipe2(from_child, O_CLOEXEC) != 0) {
    close(to_child[0]), close(to_child[1]);
    throw ExternalError(fmt::format("{}: pipe: {}", name_, strerror(errno)));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, to_child[0], 0);
  posix_spawn_file_actions_adddup2(&fa, from_child[1], 1);
  std::vector<std::string> argv_s = {spec_.program};
  argv_s.insert(argv_s.end(), spec_.args.begin(), spec_.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, spec_.program.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(to_child[0]);
  close(from_child[1]);
  in_ = to_child[1];
  out_ = from_child[0];
  if (rc != 0) {
    pid_ = -1;
    stop();
    throw ExternalError(fmt::format("{}: cannot start '{}': {}", name_, spec_.program, strerror(rc)));
  }
  fcntl(in_, F_SETFL, fcntl(in_, F_GETFL) | O_NONBLOCK);
  fcntl(out_, F_SETFL, fcntl(out_, F_GETFL) | O_NONBLOCK);
}

/// Closes the client's stdin, gives it a second to exit, then kills it.
void ExecChannel::stop(bool kill_now) {
  if (in_ >= 0) close(in_), in_ = -1;
  if (out_ >= 0) close(out_), out_ = -1;
  if (pid_ <= 0) return;
  const auto until = Clock::now() + std::chrono::seconds(1);
  while (!kill_now && Clock::now() < until) {
    if (waitpid(pid_, nullptr, WNOHANG) == pid_) return void(pid_ = -1);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

/// How the client ended, after its pipe closed ("exited with status 3", "killed by signal 11 ...").
std::string ExecChannel::exit_status() {
  if (pid_ <= 0) return "is not running";
  int st = 0;
  pid_t got = 0;
  for (int i = 0; i < 200 && (got = waitpid(pid_, &st, WNOHANG)) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (got != pid_) return "closed its output";
  pid_ = -1;
  if (WIFEXITED(st)) return fmt::format("exited with status {}", WEXITSTATUS(st));
  if (WIFSIGNALED(st)) return fmt::format("was killed by signal {} ({})", WTERMSIG(st), strsignal(WTERMSIG(st)));
  return "ended";
}

void ExecChannel::fail(const std::string& what) {
  stop(true);
  throw ExternalError(fmt::format("{}: {}", where_(), what));
}

void ExecChannel::fail_ended(const std::string& expected) {
  const std::string how = exit_status();
  fail(fmt::format("the program {} while the harness waited for {}", how, expected));
}

void ExecChannel::write_all(const std::string& data, Clock::time_point deadline) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = write(in_, data.data() + done, data.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EPIPE) fail_ended("it to read the frame");
    if (n < 0 && errno != EAGAIN && errno != EINTR) fail(fmt::format("write: {}", strerror(errno)));
    wait_fd(in_, POLLOUT, deadline, "it to read the frame");
  }
}

void ExecChannel::wait_fd(int fd, short events, Clock::time_point deadline, const std::string& expected) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0)
      fail(started_ ? fmt::format("no answer within {} s (--exec-timeout) while the harness waited for {}",
                                     spec_.frame_timeout, expected)
                       : fmt::format("no hello line within {} s", spec_.start_timeout));
    pollfd p{fd, events, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (r > 0) return;
    if (r < 0 && errno != EINTR) fail(fmt::format("poll: {}", strerror(errno)));
  }
}

/// Appends what the client wrote to buf_; false at end of file.
bool ExecChannel::fill(Clock::time_point deadline, const std::string& expected) {
  wait_fd(out_, POLLIN, deadline, expected);
  char chunk[65536];
  const ssize_t n = read(out_, chunk, sizeof chunk);
  if (n > 0) {
    buf_.append(chunk, static_cast<size_t>(n));
    return true;
  }
  if (n == 0) return false;
  if (errno == EAGAIN || errno == EINTR) return true;
  fail(fmt::format("read: {}", strerror(errno)));
}

std::string ExecChannel::read_line(Clock::time_point deadline, const std::string& expected) {
  for (;;) {
    const size_t nl = buf_.find('\n', pos_);
    if (nl != std::string::npos) {
      std::string line = buf_.substr(pos_, nl - pos_);
      pos_ = nl + 1;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    if (buf_.size() - pos_ > (1u << 20)) fail(fmt::format("a line over 1 MiB where it should write {}", expected));
    compact();
    if (!fill(deadline, expected)) {
      if (!started_) {
        const std::string how = exit_status();
        fail(fmt::format("the program {} before writing its hello line{}", how,
                         buf_.size() > pos_ ? " (it wrote '" + excerpt(buf_.substr(pos_)) + "')" : ""));
      }
      fail_ended(expected);
    }
  }
}

const char* ExecChannel::read_bytes(size_t n, Clock::time_point deadline, const std::string& expected) {
  while (buf_.size() - pos_ < n) {
    compact();
    if (!fill(deadline, expected)) fail_ended(expected);
  }
  const char* p = buf_.data() + pos_;
  pos_ += n;
  return p;
}
void ExecChannel::compact() {
  if (pos_ > 0) buf_.erase(0, pos_), pos_ = 0;
}

}  // namespace storm::harness
