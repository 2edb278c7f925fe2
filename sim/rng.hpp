#pragma once
// Seeded, counter-derived random numbers. Every stream is derived from (seed, stream id), so a
// scan's noise depends only on the seed and the scan index: same inputs, same bytes out, and the
// result does not depend on which thread or in which order scans are simulated. The generators
// are written here (not <random>'s distributions) because the standard leaves their algorithms
// to the library, and the output files must be identical everywhere.
#include <array>
#include <cmath>
#include <cstdint>

namespace storm::sim {

constexpr uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// xoshiro256** seeded through splitmix64 from (seed, stream).
class Rng {
 public:
  Rng(uint64_t seed, uint64_t stream) {
    uint64_t s = splitmix64(seed ^ splitmix64(stream + 0x51ed2701ULL));
    for (auto& w : s_) {
      s = splitmix64(s);
      w = s;
    }
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal: Marsaglia & Tsang's ziggurat (128 layers), exact in distribution. The fast
  /// path (98.8 % of draws) is one integer compare and one multiply; the simulator draws three
  /// per firing.
  double normal() {
    const Ziggurat& z = kZiggurat;
    for (;;) {
      const uint64_t bits = next();
      const auto i = static_cast<size_t>(bits & 127u);
      const double sign = 1.0 - 2.0 * static_cast<double>((bits >> 7) & 1u);
      const uint64_t m = bits >> 11;  // 53-bit magnitude
      const double x = static_cast<double>(m) * z.w[i];
      if (m < z.k[i]) return sign * x;
      if (i == 0) {  // the tail beyond r
        double a, b;
        do {
          a = -std::log(1.0 - uniform()) / Ziggurat::kR;
          b = -std::log(1.0 - uniform());
        } while (2.0 * b < a * a);
        return sign * (Ziggurat::kR + a);
      }
      if (z.f[i + 1] + uniform() * (z.f[i] - z.f[i + 1]) < std::exp(-0.5 * x * x)) return sign * x;
    }
  }

 private:
  struct Ziggurat {
    static constexpr double kR = 3.442619855899;       // start of the tail
    static constexpr double kV = 9.91256303526217e-3;  // area of each layer
    std::array<double, 129> x{}, f{};                  // layer edges, decreasing; f = exp(-x^2/2)
    std::array<double, 128> w{};                       // x[i] / 2^53: magnitude to value
    std::array<uint64_t, 128> k{};  // 2^53 x[i+1] / x[i]: below it, inside the layer's core
    Ziggurat() {
      x[0] = kV / std::exp(-0.5 * kR * kR);
      x[1] = kR;
      for (size_t i = 1; i < 128; ++i)
        x[i + 1] = i + 1 < 128 ? std::sqrt(-2.0 * std::log(kV / x[i] + std::exp(-0.5 * x[i] * x[i]))) : 0.0;
      for (size_t i = 0; i < 129; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
      for (size_t i = 0; i < 128; ++i) {
        w[i] = x[i] * 0x1.0p-53;
        k[i] = static_cast<uint64_t>(x[i + 1] / x[i] * 0x1.0p53);
      }
    }
  };
  static inline const Ziggurat kZiggurat{};
  static constexpr uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4]{};
};

}  // namespace storm::sim
