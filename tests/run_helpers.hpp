#pragma once
// Jobs run and compared in the harness's tests (test_harness.cpp, test_replay.cpp).
#include <string>

#include "harness/run.hpp"

namespace storm::test {

/// A simulated job of `file` for `seconds`, the scenario's own seed; `config`: a detector
/// configuration file (empty: the defaults).
harness::RunResult run_scenario(const std::string& file, double seconds,
                                const std::string& detectors = "storm-ng,dynablox,lvdot-nc",
                                const std::string& config = "");
/// Both scorings' counts at every threshold, and the causes, equal (position errors to 1e-4 m).
/// The same counts, misses' causes and false positives' causes; with obstacles_known_in_both false
/// (a recording against the simulated run: recordings do not know the static obstacles), a false
/// positive's "static" counts as "other".
void check_same_counts(const harness::RunResult& a, const harness::RunResult& b, bool obstacles_known_in_both = true);

}  // namespace storm::test
