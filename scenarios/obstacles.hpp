#pragma once
// Static obstacles like the paper's lab: collapsible tables on thin legs, pillars of stacked
// interlocking foam blocks, standing foam panels, plain boxes; and their procedural placement.
#include <string>
#include <vector>

#include "scenarios/spec.hpp"
#include "sim/footprint.hpp"
#include "sim/mesh.hpp"
#include "sim/rng.hpp"

namespace storm::scenarios {

using sim::Rect;
using sim::Vec2;

/// A solid box of an obstacle (world frame, turned by yaw about z): the exact volume a body must
/// not enter. A table is its top, legs and crossbars, not its whole footprint.
struct Solid {
  sim::Vec3 center = sim::Vec3::Zero();
  sim::Vec3 half = sim::Vec3::Zero();
  double yaw = 0;
  [[nodiscard]] bool contains(const sim::Vec3& p) const;
};

struct Obstacle {
  std::string name, kind;
  Rect footprint;     // on the floor
  double height = 0;  // m, top of the obstacle
  sim::Mesh mesh;     // world frame
  std::vector<Solid> solids;
};

/// Builds one obstacle at (x, y, yaw) with the spec's overrides; sizes the spec leaves open vary
/// slightly per instance, drawn from rng.
Obstacle make_obstacle(const FixedObstacle& spec, sim::Rng& rng, const std::string& name);

/// The fixed obstacles, then `random.count` random ones, deterministic from the seed: inside the
/// room, min_gap apart from each other and from the fixed ones, keep_clear from the sensor.
/// Throws ScenarioError (file:line) for an obstacle outside the room, overlapping fixed
/// obstacles, or more random obstacles than fit.
std::vector<Obstacle> place_obstacles(const ScenarioSpec& spec);

/// Distance from a point on the floor to the nearest obstacle footprint (inf without obstacles).
double nearest_obstacle(const std::vector<Obstacle>& obstacles, const Vec2& p);

}  // namespace storm::scenarios
