#pragma once
// The random thinning's generator: the sequence glibc's rand() gives after srand(seed) (its
// additive feedback generator, r[i] = r[i-3] + r[i-31] mod 2^32 over a Park-Miller seeded table,
// the first 310 values discarded, each output r >> 1). The original LV-DOT calls rand() unseeded,
// which is srand(1); a generator of our own keeps each detector's sequence apart from every other
// user of rand() in the process, so runs are the same bytes whatever else runs beside them.
#include <array>
#include <cstddef>
#include <cstdint>

namespace storm::detector::lvdot {

class GlibcRand {
 public:
  static constexpr int32_t kMax = 2147483647;  // RAND_MAX
  explicit GlibcRand(uint32_t seed = 1) { reseed(seed); }
  void reseed(uint32_t seed) {
    std::array<int32_t, 31> t{};
    t[0] = static_cast<int32_t>(seed == 0 ? 1 : seed);
    for (std::size_t i = 1; i < 31; ++i) {  // 16807 * t[i-1] mod (2^31 - 1), without overflow (Schrage)
      const int64_t hi = t[i - 1] / 127773, lo = t[i - 1] % 127773;
      int64_t w = 16807 * lo - 2836 * hi;
      if (w < 0) w += 2147483647;
      t[i] = static_cast<int32_t>(w);
    }
    for (std::size_t i = 0; i < 31; ++i) r_[i] = static_cast<uint32_t>(t[i]);
    front_ = 3;  // r[i] = r[i - 31] + r[i - 3]: the two taps 3 apart in a ring of 31
    rear_ = 0;
    for (int i = 0; i < 310; ++i) (void)next();
  }
  /// The next value in [0, kMax], as rand() returns it.
  int32_t next() {
    r_[front_] += r_[rear_];
    const auto out = static_cast<int32_t>(r_[front_] >> 1);
    front_ = front_ + 1 == 31 ? 0 : front_ + 1;
    rear_ = rear_ + 1 == 31 ? 0 : rear_ + 1;
    return out;
  }

 private:
  std::array<uint32_t, 31> r_{};
  std::size_t front_ = 3, rear_ = 0;
};

}  // namespace storm::detector::lvdot
