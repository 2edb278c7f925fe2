#pragma once
// The two kinds of bad input the harness reports and the CLI turns into exit code 2: a file,
// folder or value that cannot be used (InputError), and a bad flag or flag value (UsageError,
// printed with a hint to the verb's --help).
#include <stdexcept>

namespace storm::harness {

/// Input that cannot be used (a bad file, folder or value): the CLI exits 2 with the message.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A usage error (bad flag or value): printed with a hint to --help, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace storm::harness
