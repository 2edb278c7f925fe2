#include "cli/cli.hpp"

#include <fmt/format.h>
#include <cxxopts.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "harness/external.hpp"
#include "harness/errors.hpp"
#include "harness/run.hpp"
#include "models/dataset.hpp"
#include "models/gridnet.hpp"
#include "harness/source.hpp"
#include "scenarios/loader.hpp"
#include "common/atomic_file.hpp"
#include "storm_version.hpp"

namespace storm::cli {

using harness::ExternalError;
using harness::InputError;
using harness::UsageError;

const std::vector<Verb>& verbs() {
  static const std::vector<Verb> v = {
      {"demo", "the built-in demo: every detector on the demo room, scored, Table I layout", cmd_demo},
      {"run", "simulate a scenario, run detectors on identical scans, score them (results.json)", cmd_run},
      {"replay", "run detectors on a recording (KITTI-style, PCD or ROS 1 bags); score it if it has truth",
       cmd_replay},
      {"score", "score detections recorded offline (CSV) on a scenario or recording, like storm run", cmd_score},
      {"suite", "run a suite: scenario x seed jobs, criteria, JUnit XML; --jobs, --shard I/N", cmd_suite},
      {"merge", "join the output folders of a suite's shards", cmd_merge},
      {"slurm", "a suite, sweep or dataset as a Slurm job array of shards and a merge job; --resume", cmd_slurm},
      {"sweep", "the paper's experiments over seeds: Tables I, II and III", cmd_sweep},
      {"fidelity", "how close our tables come to the paper's (and our dynablox to the original's)", cmd_fidelity},
      {"dataset", "write GridNet's training data (SemanticKITTI-MOS layout + BEV targets) from a recipe",
       cmd_dataset},
      {"train", "train GridNet on a dataset (models/gridnet.pt)", cmd_train},
      {"evaluate", "GridNet on a dataset's val/test: cells, false blobs, storm-ng misses it recovers",
       cmd_evaluate},
      {"simulate", "simulate scans and write them (SemanticKITTI-style, PCD or a ROS 1 bag) with truth",
       cmd_simulate},
      {"scenario", "check scenario and suite files, draw a scenario's top view", cmd_scenario},
      {"report", "a report (README.md + index.html + figures) from results.json files", cmd_report},
      {"view", "bird's-eye views (PNG + AVI video) of detectors side by side on a scenario", cmd_view},
      {"bench", "measure per-scan times (storm bench sim)", cmd_bench},
      {"soak", "simulate and detect for an hour (or --minutes): memory and per-scan time per minute", cmd_soak},
  };
  return v;
}

namespace {
void print_help() {
  fmt::print(
      "storm {}: simulation-in-the-loop harness for the STORM LiDAR dynamic-object detector\n\n"
      "usage: storm <verb> [options]      storm <verb> --help for each verb's options\n\nverbs:\n",
      STORM_VERSION);
  for (const auto& v : verbs()) fmt::print("  {:<10} {}\n", v.name, v.summary);
  fmt::print(
      "\nexamples:\n"
      "  storm demo                                   # the demo room, 5 s, every detector scored\n"
      "  storm run scenarios/paper/humans_16.yaml --out out/h16\n"
      "  storm replay out/h16-scans --detector storm-ng\n"
      "  storm simulate --demo --seconds 5 --out out/demo\n"
      "  storm simulate scenarios/paper/humans_16.yaml --out out/h16\n"
      "  storm scenario check scenarios/paper/*.yaml\n"
      "  storm bench sim\n");
}
}  // namespace

int run_cli(int argc, char** argv) {
  if (argc < 2) {
    print_help();
    return 2;
  }
  const std::string first = argv[1];
  harness::set_command_line(argc, argv);
  if (first == "--help" || first == "-h" || first == "help") {
    print_help();
    return 0;
  }
  if (first == "--version" || first == "-V") {
    fmt::print("storm {} (commit {})\n", STORM_VERSION, STORM_COMMIT);
    return 0;
  }
  for (const auto& v : verbs()) {
    if (v.name != first) continue;
    try {
      return v.run(argc - 1, argv + 1);
    } catch (const UsageError& e) {
      fmt::print(stderr, "storm {}: {}\n(see storm {} --help)\n", v.name, e.what(), v.name);
      return 2;
    } catch (const cxxopts::exceptions::exception& e) {
      fmt::print(stderr, "storm {}: {}\n(see storm {} --help)\n", v.name, e.what(), v.name);
      return 2;
    } catch (const InputError& e) {
      fmt::print(stderr, "storm {}: {}\n", v.name, e.what());
      return 2;
    } catch (const scenarios::ScenarioError& e) {
      fmt::print(stderr, "storm {}: {}\n", v.name, e.what());
      return 2;
    } catch (const common::OutputError& e) {
      fmt::print(stderr, "storm {}: {}\n", v.name, e.what());
      return 2;
    } catch (const models::DatasetError& e) {  // training data missing, damaged or of another grid
      fmt::print(stderr, "storm {}: {}\n", v.name, e.what());
      return 2;
    } catch (const models::ModelError& e) {  // a missing, truncated or foreign model file
      fmt::print(stderr, "storm {}: {}\n", v.name, e.what());
      return 2;
    } catch (const std::filesystem::filesystem_error& e) {  // an unreadable file or folder
      fmt::print(stderr, "storm {}: cannot read or write '{}': {}\n", v.name, e.path1().string(), e.code().message());
      return 2;
    } catch (const std::invalid_argument& e) {  // a bad configuration value
      fmt::print(stderr, "storm {}: {}\n", v.name, e.what());
      return 2;
    } catch (const ExternalError& e) {  // an external detector failed its job
      fmt::print(stderr, "storm {}: detector failed: {}\n", v.name, e.what());
      return 1;
    } catch (const std::exception& e) {
      fmt::print(stderr, "storm {}: error: {}\n", v.name, e.what());
      return 3;
    }
  }
  fmt::print(stderr, "storm: unknown verb '{}'; verbs are:", first);
  for (const auto& v : verbs()) fmt::print(stderr, " {}", v.name);
  fmt::print(stderr, "\n(see storm --help)\n");
  return 2;
}

}  // namespace storm::cli
