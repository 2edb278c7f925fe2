// The flags storm suite, merge, sweep and fidelity share, and what they do with a suite's outcome.
#include "cli/suite_flags.hpp"

#include <thread>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/options.hpp"

namespace storm::cli {

using namespace harness;
namespace fs = std::filesystem;

int suite_exit(const SuiteOutcome& s) {
  if (s.bad_input()) {
    fmt::print(stderr, "{} of {} jobs have a scenario that does not build (storm scenario check names them)\n",
               s.bad_input(), s.jobs.size());
    return 2;
  }
  return s.failed() ? 1 : 0;
}

size_t jobs_flag(const cxxopts::ParseResult& r) {
  if (!r.count("jobs")) return 1;
  const int n = r["jobs"].as<int>();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (n < 1 || n > 256)
    throw UsageError(fmt::format("--jobs {}: allowed 1 .. 256 (this machine has {} cores)", n, cores));
  return static_cast<size_t>(n);
}

SuiteOptions suite_options(const cxxopts::ParseResult& r) {
  SuiteOptions o;
  if (r.count("out")) o.out = r["out"].as<std::string>();
  o.jobs = jobs_flag(r);
  if (r.count("shard")) o.shard = parse_shard(r["shard"].as<std::string>());
  o.resume = r.count("resume") > 0;
  if (o.resume && o.out.empty()) throw UsageError("--resume needs --out (the folder of the interrupted run)");
  o.quiet = r.count("quiet") > 0;
  if (r.count("detector-config")) o.detector_config = r["detector-config"].as<std::string>();
  if (r.count("exec-timeout")) o.exec_timeout = exec_timeout_flag(r["exec-timeout"].as<double>());
  if (r.count("seconds")) {
    o.seconds = seconds_flag(r["seconds"].as<double>());
  }
  return o;
}

void add_suite_flags(cxxopts::OptionAdder& add) {
  add("out", "folder for jobs/<id>/results.json + frames.csv, suite.json, junit.xml",
      cxxopts::value<std::string>());
  add("jobs", "jobs run in parallel on local cores (default 1)", cxxopts::value<int>());
  add("shard", "run only shard I of N (0 <= I < N): jobs j with j mod N = I", cxxopts::value<std::string>());
  add("resume", "keep the jobs of --out that finished (their results.json exists), run the rest");
  add("seconds", "cut every scenario to this many seconds", cxxopts::value<double>());
  add("detector-config", "YAML overrides of the detectors' configurations", cxxopts::value<std::string>());
  add("exec-timeout", "s an exec: detector may take per frame (default 10)", cxxopts::value<double>());
  add("quiet", "no progress bar");
}

std::vector<RunResult> finished_runs(const SuiteOutcome& s, int& exit_code) {
  size_t errors = 0;
  for (const auto& jo : s.jobs)
    if (!jo.error.empty()) fmt::print(stderr, "error: job {}: {}\n", jo.job.id, jo.error), ++errors;
  if (errors) {
    fmt::print(stderr, "{} of {} jobs did not finish: no tables\n", errors, s.jobs.size());
    exit_code = s.bad_input() ? 2 : 1;
    return {};
  }
  std::vector<RunResult> runs;
  for (const auto& jo : s.jobs) runs.push_back(jo.result);
  return runs;
}

}  // namespace storm::cli
