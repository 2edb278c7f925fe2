#pragma once
// Crash-safe file output: a file appears under its final name only once it is complete.
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace storm::sim {

/// A file or folder that cannot be written (the message names it and the system's reason).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `data` to `path` through a temporary file in the same folder, then renames it into
/// place. Throws OutputError naming the path and the system's reason on any failure; the
/// temporary is removed and an existing file at `path` is left as it was.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);
/// Creates the folder (and parents); throws OutputError naming it if it cannot be made or
/// is not writable.
void ensure_writable_dir(const std::filesystem::path& dir);

}  // namespace storm::sim
