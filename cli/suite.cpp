// storm suite: scenario x seed jobs, criteria, JUnit XML, shards.
#include <filesystem>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "cli/suite_flags.hpp"
#include "harness/suite.hpp"
#include "scenarios/loader.hpp"

namespace storm::cli {

using namespace harness;
namespace fs = std::filesystem;

// storm suite's options and help.
static VerbOptions suite_verb_options() {
  VerbOptions opts(
      "storm suite",
      "Run a suite (../shared/SCENARIOS.md): every job x seed with the suite's detectors on identical\n"
      "scans, check each criterion, print expected and actual values, write JUnit XML and JSON.\n"
      "Exit 0 when every criterion passes, 1 when one fails, 2 on bad input.\n\n"
      "examples:\n  storm suite scenarios/suites/ci.yaml --jobs 2 --out out/ci\n"
      "  storm suite scenarios/suites/paper.yaml --shard $SLURM_ARRAY_TASK_ID/8 --out "
      "out/paper-$SLURM_ARRAY_TASK_ID\n"
      "  storm merge out/paper-* --out out/paper\n");
  auto add = opts.add();
  add_suite_flags(add);
  add("seeds", "comma-separated seeds instead of the suite's", cxxopts::value<std::string>());
  add("suite", "suite file", cxxopts::value<std::vector<std::string>>());
  opts.positional("suite", "SUITE.yaml");
  return opts;
}

int cmd_suite(int argc, char** argv) {
  VerbOptions opts = suite_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const std::string suite_file = one_positional(r, "suite", "name one suite file");
  const SuiteOptions o = suite_options(r);
  auto suite = scenarios::load_suite(suite_file);
  if (r.count("seeds")) suite.seeds = seeds_flag(r["seeds"].as<std::string>());
  const SuiteOutcome s = run_suite(suite, o);
  print_summary(stdout, s);
  if (!o.out.empty()) fmt::print("written: {0}/suite.json, {0}/junit.xml, {0}/jobs/\n", o.out.string());
  return suite_exit(s);
}

}  // namespace storm::cli
