#pragma once
// 2D footprints on the floor (z up): oriented rectangles, their distances and overlaps. Used to
// place obstacles, plan walking paths and measure an actor's proximity to obstacles.
#include <array>
#include <vector>

#include <Eigen/Core>

namespace storm::sim {

using Vec2 = Eigen::Vector2d;

struct Rect {
  Vec2 center = Vec2::Zero();
  Vec2 half = Vec2::Zero();  // half extents along the rectangle's own x and y
  double yaw = 0;            // rad
  [[nodiscard]] std::array<Vec2, 4> corners() const;
  [[nodiscard]] bool contains(const Vec2& p) const;
};

/// Distance from p to the rectangle (0 inside).
double distance(const Rect& r, const Vec2& p);
/// Distance between two rectangles (0 when they touch or overlap).
double distance(const Rect& a, const Rect& b);
/// Whether every corner of r lies inside the axis-aligned room [-x/2, x/2] x [-y/2, y/2], `margin` in.
bool inside_room(const Rect& r, double room_x, double room_y, double margin = 0.0);

}  // namespace storm::sim
