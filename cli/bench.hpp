#pragma once
// What the storm bench targets share (cli/bench.cpp, cli/bench_gridnet.cpp, cli/bench_replay.cpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenarios/builder.hpp"
#include "sim/builtin_scenes.hpp"

namespace storm::cli {

/// --cpu N: a benchmark on one named core (this VM's cores differ in speed); -1 leaves it open.
/// Throws UsageError when the core cannot be had.
void pin_to_core(int cpu);
/// The q-quantile (0..1) of `v`, nearest rank.
double percentile(std::vector<double> v, double q);

/// The world a benchmark runs in: a scenario file's, or the built-in bench room with `obstacles`
/// and `movers`, covering `frames` scans (UsageError when the scenario is shorter).
struct BenchWorld {
  std::optional<sim::BuiltinScene> bench;
  std::optional<scenarios::BuiltScenario> built;
  sim::SimulatorConfig cfg;
  std::string what;
  BenchWorld(const std::optional<std::string>& scenario, int obstacles, int movers, uint64_t seed, int frames);
  sim::World& world() { return built ? built->world : bench->world; }
  [[nodiscard]] const sim::SensorRig& rig() const { return built ? built->rig : bench->rig; }
};

/// storm bench replay.
int bench_replay(int argc, char** argv);
/// storm bench gridnet.
int bench_gridnet(int argc, char** argv);

}  // namespace storm::cli
