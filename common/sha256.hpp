#pragma once
// SHA-256 (FIPS 180-4), from Debian's nettle: the checksum in model files' headers and the
// model-file hashes that results and reports carry (the digest `sha256sum` prints, so a user can
// check which model produced a number).
#include <filesystem>
#include <string>
#include <string_view>

#include "common/errors.hpp"

namespace storm::common {

/// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);
/// Digest of a file's bytes; throws ReadError naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace storm::common
