#pragma once
// SHA-256 (FIPS 180-4): the checksum in model files' headers, and the model-file hashes that
// results and reports carry (the same digest `sha256sum` prints, so a user can check which model
// produced a number).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace storm::sim {

/// Incremental digest: update() any number of times, then hex() once.
class Sha256 {
 public:
  void update(std::string_view bytes);
  /// Lower-case hex digest of everything given to update().
  std::string hex();

 private:
  void compress();
  std::array<uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};
  size_t fill_ = 0;
  uint64_t bits_ = 0;
};

/// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace storm::sim
