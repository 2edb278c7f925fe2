#pragma once
// One background thread kept for a detector's life that runs one task at a time: storm's GridNet
// work on a scan (its answer, then its work for the next scan). A thread started per scan would
// do the same, but a kept one can be pinned to a core, away from the OGM pipeline's (the two
// share this machine's caches and slow each other down: models/README.md, "On a flying sensor").
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace storm::detector {

class Worker {
 public:
  /// cpu >= 0: the thread runs on that core only; throws std::invalid_argument when it cannot.
  explicit Worker(int cpu = -1);
  /// Waits for the task in hand, then ends the thread (what the task threw is dropped).
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  /// Runs `task` in the thread; waits first for the one before (and rethrows what it threw).
  void post(std::function<void()> task);
  /// Waits until the task in hand is done; rethrows what it threw, once.
  void wait();

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable cv_;
  std::function<void()> task_;
  bool busy_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace storm::detector
