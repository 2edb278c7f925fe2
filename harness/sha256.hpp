#pragma once
// SHA-256 (FIPS 180-4), for the model-file hashes that results and reports carry: the same digest
// `sha256sum` prints, so a user can check which model produced a number.
#include <filesystem>
#include <string>
#include <string_view>

namespace storm::harness {

/// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);
/// Digest of a file's bytes; throws InputError naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace storm::harness
