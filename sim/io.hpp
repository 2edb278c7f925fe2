#pragma once
// Crash-safe file output: a file appears under its final name only once it is complete.
#include <filesystem>
#include <string_view>

namespace storm::sim {

/// Writes `data` to `path` through a temporary file in the same folder, then renames it into
/// place. Throws std::runtime_error naming the path and the system's reason on any failure; the
/// temporary is removed and an existing file at `path` is left as it was.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);
/// Creates the folder (and parents); throws std::runtime_error naming it if it cannot be made or
/// is not writable.
void ensure_writable_dir(const std::filesystem::path& dir);

}  // namespace storm::sim
