#pragma once
// The flags storm suite, sweep and fidelity share (--out, --jobs, --shard, --resume, --seconds,
// --detector-config, --exec-timeout, --quiet), in cmd_suite.cpp.
#include <cxxopts.hpp>

#include "harness/suite.hpp"

namespace storm::harness {

void add_suite_flags(cxxopts::OptionAdder& add);
SuiteOptions suite_options(const cxxopts::ParseResult& r);
size_t jobs_flag(const cxxopts::ParseResult& r);

}  // namespace storm::harness
