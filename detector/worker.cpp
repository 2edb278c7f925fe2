#include "detector/worker.hpp"

#include <pthread.h>
#include <sched.h>

#include <stdexcept>
#include <string>

namespace storm::detector {

Worker::Worker(int cpu) : pinned_(cpu >= 0) {
  if (!pinned_) return;
  thread_ = std::thread([this] { loop(); });
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu < CPU_SETSIZE) CPU_SET(cpu, &set);
  if (cpu >= CPU_SETSIZE || pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set) != 0) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
    throw std::invalid_argument("cpu " + std::to_string(cpu) + ": this machine has no such core (allowed -1: any, or 0 .. " +
                                std::to_string(std::thread::hardware_concurrency() - 1) + ")");
  }
}

Worker::~Worker() {
  if (!pinned_) {
    if (thread_.joinable()) thread_.join();
    return;
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !busy_; });
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Worker::post(std::function<void()> task) {
  wait();
  if (!pinned_) {
    thread_ = std::thread([this, task = std::move(task)] {
      try {
        task();
      } catch (...) {
        error_ = std::current_exception();  // read after the join in wait()
      }
    });
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = std::move(task);
    busy_ = true;
  }
  cv_.notify_all();
}

void Worker::wait() {
  std::exception_ptr error;
  if (!pinned_) {
    if (thread_.joinable()) thread_.join();
    std::swap(error, error_);
  } else {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !busy_; });
    std::swap(error, error_);
  }
  if (error) std::rethrow_exception(error);
}

void Worker::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return busy_ || stop_; });
    if (!busy_) return;  // stopped with nothing in hand
    auto task = std::move(task_);
    lock.unlock();
    std::exception_ptr error;
    try {
      task();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    busy_ = false;
    cv_.notify_all();
  }
}

}  // namespace storm::detector
