#pragma once
// The `storm` command line: one binary, one verb per job, one file per verb (cli/<verb>.cpp).
// Each verb parses its options through cli/options.hpp and has --help with an example.
#include <functional>
#include <string>
#include <vector>

namespace storm::cli {

struct Verb {
  std::string name;
  std::string summary;
  std::function<int(int argc, char** argv)> run;  // argv[0] is the verb
};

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
int cmd_slurm(int argc, char** argv);
int cmd_sweep(int argc, char** argv);
int cmd_fidelity(int argc, char** argv);
int cmd_dataset(int argc, char** argv);
int cmd_train(int argc, char** argv);
int cmd_evaluate(int argc, char** argv);
int cmd_simulate(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_scenario(int argc, char** argv);

}  // namespace storm::cli
