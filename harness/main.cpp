#include "harness/cli.hpp"

int main(int argc, char** argv) { return storm::harness::run_cli(argc, argv); }
