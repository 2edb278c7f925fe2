#pragma once
// The `storm` command line: one binary, one verb per job. Each verb parses its own options with
// cxxopts and has --help with an example.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace storm::harness {

/// A usage error (bad flag or value): printed with a hint to --help, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Verb {
  std::string name;
  std::string summary;
  std::function<int(int argc, char** argv)> run;  // argv[0] is the verb
};

/// --seconds's value checked (0.1 .. 3600 s of simulated time); throws UsageError otherwise.
double seconds_flag(double seconds);
/// --seeds "1,2,3": whole numbers >= 0; throws UsageError naming the bad one.
std::vector<uint64_t> seeds_flag(const std::string& list);

const std::vector<Verb>& verbs();
/// Runs the CLI: returns the process exit code; errors are printed to stderr.
int run_cli(int argc, char** argv);

int cmd_demo(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_score(int argc, char** argv);
int cmd_report(int argc, char** argv);
int cmd_view(int argc, char** argv);
int cmd_soak(int argc, char** argv);
int cmd_suite(int argc, char** argv);
int cmd_merge(int argc, char** argv);
int cmd_sweep(int argc, char** argv);
int cmd_fidelity(int argc, char** argv);
int cmd_dataset(int argc, char** argv);
int cmd_train(int argc, char** argv);
int cmd_evaluate(int argc, char** argv);
int cmd_simulate(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_scenario(int argc, char** argv);

}  // namespace storm::harness
