// The storm binary: everything is in the verbs (cli/cli.hpp).
#include "cli/cli.hpp"

int main(int argc, char** argv) { return storm::cli::run_cli(argc, argv); }
