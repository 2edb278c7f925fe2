#pragma once
// The pipes to an external detector's program (harness/external.hpp): started with posix_spawnp,
// fed and read without blocking past a deadline, stopped (stdin closed, a second's grace, then
// SIGKILL). Every failure is an ExternalError naming the detector, where in the job it happened
// (`where`), what the harness waited for and how the program ended.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <string_view>

#include "harness/external.hpp"

namespace storm::harness {

/// Printable excerpt of what a client wrote, for error messages.
std::string excerpt(std::string_view s, size_t max = 60);

class ExecChannel {
 public:
  using Clock = std::chrono::steady_clock;
  /// `where` names the place of a failure ("NAME: at start", "NAME: frame 3 (stamp ...)").
  ExecChannel(std::string name, ExecSpec spec, std::function<std::string()> where);
  ~ExecChannel();
  ExecChannel(const ExecChannel&) = delete;
  ExecChannel& operator=(const ExecChannel&) = delete;

  /// Starts the program; throws ExternalError when it cannot.
  void start();
  /// After the hello line: timeouts are then the frame timeout's (--exec-timeout).
  void mark_started() { started_ = true; }
  /// Closes the client's stdin, gives it a second to exit (none with kill_now), then kills it.
  void stop(bool kill_now = false);
  void write_all(const std::string& data, Clock::time_point deadline);
  /// The next line the client writes (without its newline).
  std::string read_line(Clock::time_point deadline, const std::string& expected);
  /// The next `n` bytes, valid until the next read.
  const char* read_bytes(size_t n, Clock::time_point deadline, const std::string& expected);
  /// Stops the program and throws ExternalError: `where`: `what`.
  [[noreturn]] void fail(const std::string& what);

 private:
  /// How the client ended, after its pipe closed ("exited with status 3", "killed by signal 11 ...").
  std::string exit_status();
  [[noreturn]] void fail_ended(const std::string& expected);
  void wait_fd(int fd, short events, Clock::time_point deadline, const std::string& expected);
  /// Appends what the client wrote to buf_; false at end of file.
  bool fill(Clock::time_point deadline, const std::string& expected);
  void compact();

  std::string name_;
  ExecSpec spec_;
  std::function<std::string()> where_;
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  bool started_ = false;
  std::string buf_;
  size_t pos_ = 0;
};

}  // namespace storm::harness
