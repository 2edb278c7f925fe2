#include "sim/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace storm::sim {

namespace {
Vec2 to_local(const Rect& r, const Vec2& p) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const Vec2 d = p - r.center;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}
// Separating axis test for two rectangles.
bool overlap(const Rect& a, const Rect& b) {
  const auto ca = a.corners(), cb = b.corners();
  for (const Rect* r : {&a, &b}) {
    for (int k = 0; k < 2; ++k) {
      const Vec2 axis =
          k == 0 ? Vec2(std::cos(r->yaw), std::sin(r->yaw)) : Vec2(-std::sin(r->yaw), std::cos(r->yaw));
      double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
      for (const auto& p : ca) lo_a = std::min(lo_a, p.dot(axis)), hi_a = std::max(hi_a, p.dot(axis));
      for (const auto& p : cb) lo_b = std::min(lo_b, p.dot(axis)), hi_b = std::max(hi_b, p.dot(axis));
      if (hi_a < lo_b || hi_b < lo_a) return false;
    }
  }
  return true;
}
}  // namespace

std::array<Vec2, 4> Rect::corners() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Vec2 ex(c * half.x(), s * half.x()), ey(-s * half.y(), c * half.y());
  return {center - ex - ey, center + ex - ey, center + ex + ey, center - ex + ey};
}

bool Rect::contains(const Vec2& p) const {
  const Vec2 q = to_local(*this, p);
  return std::abs(q.x()) <= half.x() && std::abs(q.y()) <= half.y();
}

double distance(const Rect& r, const Vec2& p) {
  const Vec2 q = to_local(r, p).cwiseAbs() - r.half;
  return q.cwiseMax(0.0).norm();
}

double distance(const Rect& a, const Rect& b) {
  if (overlap(a, b)) return 0.0;
  const auto ca = a.corners(), cb = b.corners();
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, segment_distance(ca[i], cb[j], cb[(j + 1) % 4]));
      d = std::min(d, segment_distance(cb[i], ca[j], ca[(j + 1) % 4]));
    }
  return d;
}

bool inside_room(const Rect& r, double room_x, double room_y, double margin) {
  for (const auto& p : r.corners())
    if (std::abs(p.x()) > room_x / 2 - margin || std::abs(p.y()) > room_y / 2 - margin) return false;
  return true;
}

}  // namespace storm::sim
