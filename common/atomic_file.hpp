#pragma once
// Crash-safe file output: a file appears under its final name only once it is complete.
#include <filesystem>
#include <string>
#include <string_view>

#include "common/errors.hpp"

namespace storm::common {

/// Writes `data` to `path` through a temporary file in the same folder, then renames it into
/// place. Throws OutputError naming the path and the system's reason on any failure; the
/// temporary is removed and an existing file at `path` is left as it was.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);
/// Creates the folder (and parents); throws OutputError naming it if it cannot be made or
/// is not writable.
void ensure_writable_dir(const std::filesystem::path& dir);
/// Whether a file name is a temporary of write_file_atomic: "<final name>.tmp.<pid>".
bool is_temporary_name(const std::string& file_name);
/// Removes the temporaries a killed writer left under `dir` (recursively), only names of
/// write_file_atomic's pattern; with `prefix`, only "<prefix>.tmp.<pid>". Returns how many.
size_t remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix = "");

}  // namespace storm::common
