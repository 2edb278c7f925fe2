#pragma once
// storm's GridNet thread: runs one task at a time beside the caller (a scan's GridNet work: its
// answer, then its work for the next scan). Unpinned, each task gets a thread of its own, which
// the scheduler starts on the idlest core; pinned to a core, one thread is kept for the detector's
// life (a kept thread left to the scheduler is woken beside the thread that wakes it, and the two
// then share a core: models/README.md, "Its own core").
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace storm::detector {

class Worker {
 public:
  /// cpu >= 0: the tasks run on that core only; throws std::invalid_argument when it cannot.
  explicit Worker(int cpu = -1);
  /// Waits for the task in hand (what it threw is dropped), then ends the thread.
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  /// Runs `task` beside the caller; waits first for the one before (and rethrows what it threw).
  void post(std::function<void()> task);
  /// Waits until the task in hand is done; rethrows what it threw, once.
  void wait();

 private:
  void loop();
  const bool pinned_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::function<void()> task_;
  bool busy_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // pinned: the kept thread; unpinned: the task's own
};

}  // namespace storm::detector
