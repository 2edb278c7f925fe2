#pragma once
// The flags storm suite, sweep and fidelity share (--out, --jobs, --shard, --resume, --seconds,
// --detector-config, --exec-timeout, --quiet), in suite_flags.cpp.
#include <cxxopts.hpp>

#include "harness/suite.hpp"

namespace storm::cli {

/// 2 when a job's scenario does not build (bad input, as for storm run), else 1 when a job failed.
int suite_exit(const harness::SuiteOutcome& s);
void add_suite_flags(cxxopts::OptionAdder& add);
harness::SuiteOptions suite_options(const cxxopts::ParseResult& r);
size_t jobs_flag(const cxxopts::ParseResult& r);
/// The finished jobs' results, or, when a job did not finish, each named on stderr and `exit_code`
/// set (2 when a scenario does not build, else 1) with nothing returned.
std::vector<harness::RunResult> finished_runs(const harness::SuiteOutcome& s, int& exit_code);

}  // namespace storm::cli
