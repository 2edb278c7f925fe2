#pragma once
// The file errors of the common parts; each message names the file and what is wrong.
#include <stdexcept>

namespace storm::common {

/// A file that cannot be read, or whose contents are damaged.
struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A file or folder that cannot be written (the message names it and the system's reason).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace storm::common
