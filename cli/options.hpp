#pragma once
// The option handling every verb shares, written once: a verb's options with its help text and
// --help, positional arguments, and the flags several verbs take (--seconds, --seed, --seeds,
// the detector selection).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "harness/errors.hpp"
#include "harness/run.hpp"

namespace storm::cli {

using harness::UsageError;

/// One verb's options: `name` ("storm run") and `help` (what it does, then examples) head its
/// --help; --help itself is added here.
class VerbOptions {
 public:
  VerbOptions(const std::string& name, const std::string& help);
  /// Adds options: add()("flag", "what", cxxopts::value<T>()) ...
  cxxopts::OptionAdder add();
  /// Positional arguments go to `option` (declared with add()), shown as `shown` in the usage line.
  void positional(const std::string& option, const std::string& shown);
  /// Parses the arguments (argv[0] is the verb). On --help prints the help and returns nothing:
  /// the verb then exits 0. Bad flags throw cxxopts' exceptions (exit 2 with a hint to --help).
  std::optional<cxxopts::ParseResult> parse(int argc, char** argv);

 private:
  cxxopts::Options opts_;
};

/// The one positional argument `option` (see VerbOptions::positional); throws UsageError(`missing`)
/// when there is none or more than one.
std::string one_positional(const cxxopts::ParseResult& r, const std::string& option, const std::string& missing);
/// All the positional arguments of `option` (empty when none).
std::vector<std::string> positionals(const cxxopts::ParseResult& r, const std::string& option);

/// --seconds's value checked (0.1 .. 3600 s of simulated time); throws UsageError otherwise.
double seconds_flag(double seconds);
/// --seconds when given (checked), else 0: the scenario's own duration.
double seconds_or_scenario(const cxxopts::ParseResult& r);
/// --seeds "1,2,3": whole numbers >= 0; throws UsageError naming the bad one.
std::vector<uint64_t> seeds_flag(const std::string& list);
/// --seed when given.
std::optional<uint64_t> seed_flag(const cxxopts::ParseResult& r);
/// --z-min (m above the floor: GridNet's lowest point) when given, checked (-5 .. 2 m); throws
/// UsageError otherwise.
std::optional<double> z_min_flag(const cxxopts::ParseResult& r);
/// --detector-config and --exec-timeout (where the verb has them) as detector_specs' options.
harness::SpecOptions spec_options(const cxxopts::ParseResult& r);

}  // namespace storm::cli
