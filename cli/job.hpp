#pragma once
// What storm run, demo, replay and score share: the detector, scoring and output flags, and one
// job run and reported (the table, the breakdown, results.json) the way those flags ask.
#include <optional>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "harness/run.hpp"

namespace storm::cli {

/// --detector (default `default_detectors`), --detector-config, --exec-timeout, --burn-in, --out,
/// --per-scan, --breakdown, --scoring, --quiet.
void add_job_flags(cxxopts::OptionAdder& add, const std::string& default_detectors);
/// Runs the job on `src` with the detectors the flags name (and `recorded`, storm score's) and
/// prints what the flags ask; returns the exit code.
int run_and_report(harness::FrameSource& src, harness::SourceInfo info, const cxxopts::ParseResult& r,
                   const std::string& verb, std::vector<harness::DetectorSpec> recorded = {});

}  // namespace storm::cli
