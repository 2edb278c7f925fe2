#pragma once
// The actors' paths of build_scenario (builder.cpp): people and boxes on routes over the free
// floor (ground_paths.cpp), quadcopters on smooth flights clear of the obstacles
// (flight_paths.cpp). Each actor draws from its own random stream, so adding one leaves the others'
// paths as they were.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/builder.hpp"
#include "scenarios/free_space.hpp"

namespace storm::scenarios {

inline constexpr uint64_t kActorStream = 1ULL << 51;  // RNG streams of the actors (per actor index)

// Where a roaming actor has been, on a 1 m grid of the floor. Of a few valid next goals it takes
// the one in the least visited cell, so that a run covers the room evenly, as a walker or a pilot
// in the lab goes everywhere, and runs of different seeds spend like times near and far.
class Coverage {
 public:
  Coverage(double rx, double ry) : rx_(rx), ry_(ry), nx_(cells(rx)), ny_(cells(ry)), n_(static_cast<size_t>(nx_ * ny_), 0) {}
  [[nodiscard]] int visits(const Vec2& p) const { return n_[index(p)]; }
  void add_segment(const Vec2& a, const Vec2& b) {
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.25));
    for (int k = 1; k <= steps; ++k) ++n_[index(a + (b - a) * (static_cast<double>(k) / steps))];
  }
  static constexpr int kCandidates = 6;

 private:
  static int cells(double size) { return std::max(1, static_cast<int>(std::ceil(size))); }
  [[nodiscard]] size_t index(const Vec2& p) const {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x() + rx_ / 2) / rx_ * nx_)), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y() + ry_ / 2) / ry_ * ny_)), 0, ny_ - 1);
    return static_cast<size_t>(iy * nx_ + ix);
  }
  double rx_, ry_;
  int nx_, ny_;
  std::vector<int> n_;
};

/// Every person of the spec: routes on the free floor (clear of `keep_out`), walked together so
/// that they avoid each other; their bodies are added to b.world.
void add_people(BuiltScenario& b, const std::vector<Obstacle>& keep_out, double t_end);
/// spec.actors[i], a box: its route on the free floor.
void add_box(BuiltScenario& b, size_t i, const std::vector<Obstacle>& keep_out, double t_end);
/// spec.actors[i], a quadcopter: its flight, clear of `keep_out`, the walls and the ceiling.
void add_quadcopter(BuiltScenario& b, size_t i, const std::vector<Obstacle>& keep_out, double t_end);

}  // namespace storm::scenarios
