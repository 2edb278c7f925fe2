#include "harness/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace storm::harness {

bool stderr_is_tty() { return ::isatty(2) == 1; }

Progress::Progress(std::string label, uint64_t total, bool enabled)
    : label_(std::move(label)),
      total_(std::max<uint64_t>(1, total)),
      enabled_(enabled && stderr_is_tty()),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::set_label(const std::string& label) {
  std::lock_guard<std::mutex> lock(mu_);
  label_ = label;
}

void Progress::advance(uint64_t n) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  done_ = std::min(total_, done_ + n);
  draw(done_ == total_);
}

void Progress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drawn_ = true;
  const double frac = static_cast<double>(done_) / static_cast<double>(total_);
  const double el = std::chrono::duration<double>(now - start_).count();
  const double eta = done_ ? el / frac - el : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(frac * kWidth);
  fmt::print(stderr, "\r{} [{}{}] {:3.0f}% {}/{}  {:.0f}:{:02.0f} left \x1b[K", label_.substr(0, 40),
             std::string(static_cast<size_t>(filled), '#'),
             std::string(static_cast<size_t>(kWidth - filled), ' '), 100 * frac, done_, total_,
             std::floor(eta / 60), std::fmod(eta, 60.0));
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || !drawn_) return;
  std::lock_guard<std::mutex> lock(mu_);
  fmt::print(stderr, "\r\x1b[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace storm::harness
