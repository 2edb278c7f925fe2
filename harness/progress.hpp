#pragma once
// A progress bar with ETA on stderr for long runs; silent when stderr is not a terminal or the
// user asked for --quiet. Redraws at most 10 times a second; thread-safe for parallel jobs.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace storm::harness {

class Progress {
 public:
  Progress(std::string label, uint64_t total, bool enabled);
  ~Progress();
  /// Adds `n` units done.
  void advance(uint64_t n = 1);
  void set_label(const std::string& label);
  /// Clears the bar (before printing the summary).
  void finish();
  [[nodiscard]] bool enabled() const { return enabled_; }

 private:
  void draw(bool force);
  std::string label_;
  uint64_t total_, done_ = 0;
  bool enabled_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mu_;
};

/// Whether stderr is a terminal.
bool stderr_is_tty();

}  // namespace storm::harness
