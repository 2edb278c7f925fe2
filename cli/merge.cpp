// storm merge: join the output folders of a suite's shards.
#include <filesystem>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "cli/suite_flags.hpp"
#include "harness/suite.hpp"

namespace storm::cli {

using namespace harness;
namespace fs = std::filesystem;

// storm merge's options and help.
static VerbOptions merge_verb_options() {
  VerbOptions opts(
      "storm merge",
      "Join the output folders of a suite's shards into one result set (jobs/, suite.json,\n"
      "junit.xml). Exit 1 when a criterion failed, 2 on bad input (folders of different\n"
      "suites, a job in two shards).\n\nexample:\n  storm merge out/ci-0 out/ci-1 --out out/ci\n");
  auto add = opts.add();
  add("out", "merged folder", cxxopts::value<std::string>());
  add("dirs", "shard folders", cxxopts::value<std::vector<std::string>>());
  opts.positional("dirs", "DIR...");
  return opts;
}

int cmd_merge(int argc, char** argv) {
  VerbOptions opts = merge_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (!r.count("out")) throw UsageError("--out DIR is required");
  if (!r.count("dirs")) throw UsageError("name the shard folders to merge");
  std::vector<fs::path> dirs;
  for (const auto& d : r["dirs"].as<std::vector<std::string>>()) dirs.emplace_back(d);
  const SuiteOutcome s = merge_suites(dirs, r["out"].as<std::string>());
  print_summary(stdout, s);
  if (s.jobs.size() != s.total_jobs)
    fmt::print("note: {} of the suite's {} jobs are here: a shard is missing\n", s.jobs.size(), s.total_jobs);
  return suite_exit(s);
}

}  // namespace storm::cli
