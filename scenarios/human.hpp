#pragma once
// Walking people: where each walks (routes through free space, a simple social rule between
// walkers, sampled every 50 ms) and the articulated body that walks there (capsule limbs animated
// by a gait whose cadence and stride follow the walking speed).
#include <memory>
#include <string>
#include <vector>

#include "scenarios/free_space.hpp"
#include "sim/world.hpp"

namespace storm::scenarios {

/// The pelvis on the floor plane over time.
struct WalkSample {
  double x = 0, y = 0;
  double heading = 0;   // rad, direction the body faces (unwrapped: continuous)
  double distance = 0;  // m walked since the start (drives the gait phase)
  double speed = 0;     // m/s
};

struct WalkPath {
  double t0 = 0, dt = 0.05;
  double appear = 0;  // s: the walker's start, or later if somebody stood on its starting point
  std::vector<WalkSample> samples;
  [[nodiscard]] WalkSample at(double t) const;  // linear interpolation, clamped to the ends
  [[nodiscard]] double t_end() const { return t0 + dt * static_cast<double>(samples.size() - 1); }
};

struct Walker {
  std::vector<Vec2> route;  // free-space polyline to follow (first point: where the walker starts)
  bool loop = false;        // start over at the first point after the last
  double speed = 1.3;       // m/s preferred
  double start = 0;         // s, stands at route[0] until then
  // Narrow places: within squeeze_within m (the body's gap to the nearest obstacle or wall, its
  // centre's clearance less half_width) the speed falls in proportion to the gap, down to
  // squeeze_speed x speed where the body touches. 0: always at speed.
  double half_width = 0.3;  // m
  double squeeze_within = 0;
  double squeeze_speed = 1;
};

/// Walks all walkers together from t = 0 to t_end: each walks its route (which lies in `space`)
/// at its speed; within 1.2 m of a lower-numbered walker it steps up to 0.3 m to the right of its
/// route where the floor is free and slows while the other is ahead (the lower-numbered one keeps
/// right of way), so that two pass each other and never block each other for good.
std::vector<WalkPath> simulate_walkers(const std::vector<Walker>& walkers, const FreeSpace& space,
                                       double t_end);

struct HumanShape {
  double height = 1.75;  // m
  double build = 1.0;    // width scale, about 0.9 (slim) .. 1.15 (broad)
};

/// Half the shoulder width (with arms) of a person of this shape: how close its centre may come
/// to an obstacle before its body touches it.
double human_half_width(const HumanShape& shape);

/// A person walking along `path`: torso, head, upper and lower arms and legs as capsules, each a
/// rigid part on its own trajectory. Cadence f = 1.8 (v / 1.3)^0.5 steps/s, step length v / f,
/// hip swing asin(step / (2 leg)), knee flexion in swing, arms swinging opposite to the legs.
sim::Body make_human(const std::string& name, const HumanShape& shape, std::shared_ptr<const WalkPath> path,
                     double t_end);

}  // namespace storm::scenarios
