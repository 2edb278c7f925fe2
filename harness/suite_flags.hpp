#pragma once
// The flags storm suite, sweep and fidelity share (--out, --jobs, --shard, --resume, --seconds,
// --detector-config, --exec-timeout, --quiet), in cmd_suite.cpp.
#include <cxxopts.hpp>

#include "harness/suite.hpp"

namespace storm::harness {

void add_suite_flags(cxxopts::OptionAdder& add);
SuiteOptions suite_options(const cxxopts::ParseResult& r);
size_t jobs_flag(const cxxopts::ParseResult& r);
/// The finished jobs' results, or, when a job did not finish, each named on stderr and `exit_code`
/// set (2 when a scenario does not build, else 1) with nothing returned.
std::vector<RunResult> finished_runs(const SuiteOutcome& s, int& exit_code);

}  // namespace storm::harness
