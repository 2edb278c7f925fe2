#pragma once
// Model-file hashes for results and reports (sim/sha256.hpp has the digest itself).
#include <filesystem>
#include <string>

#include "sim/sha256.hpp"

namespace storm::harness {

using sim::sha256_hex;
/// Digest of a file's bytes; throws InputError naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace storm::harness
