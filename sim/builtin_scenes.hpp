#pragma once
// Scenes built into the simulator, for the demo and the benchmark; scenario files (scenarios/)
// build richer ones through the same World API.
#include <cstdint>
#include <string>

#include "sim/simulator.hpp"

namespace storm::sim {

struct BuiltinScene {
  std::string name;
  World world;
  SensorRig rig;
  double duration = 0;  // s that every trajectory covers
};

/// The demo room: closed 10 x 10 x 3 m, a table, a pillar and two boxes, one 0.5 x 0.5 x 1.0 m box
/// moving back and forth at 1.5 m/s, the sensor static at the room centre 0.5 m above the floor.
BuiltinScene make_demo_scene(double duration);

/// The benchmark room: 10 x 10 x 3 m with `obstacles` tables, pillars and boxes on a jittered grid
/// (deterministic from the seed) and `movers` boxes crossing it at 1..5 m/s.
BuiltinScene make_bench_scene(int obstacles, int movers, uint64_t seed, double duration);

}  // namespace storm::sim
