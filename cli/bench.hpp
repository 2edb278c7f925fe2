#pragma once
// What the storm bench targets share (cli/bench.cpp, cli/bench_replay.cpp).
#include <vector>

namespace storm::cli {

/// --cpu N: a benchmark on one named core (this VM's cores differ in speed); -1 leaves it open.
/// Throws UsageError when the core cannot be had.
void pin_to_core(int cpu);
/// The q-quantile (0..1) of `v`, nearest rank.
double percentile(std::vector<double> v, double q);
/// storm bench replay.
int bench_replay(int argc, char** argv);

}  // namespace storm::cli
