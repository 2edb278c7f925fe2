#include "scenarios/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace storm::scenarios {

FreeSpace::FreeSpace(double room_x, double room_y, const std::vector<Obstacle>& obstacles, double clearance,
                     double resolution)
    : room_x_(room_x),
      room_y_(room_y),
      clearance_(clearance),
      res_(resolution),
      nx_(static_cast<int>(std::ceil(room_x / resolution))),
      ny_(static_cast<int>(std::ceil(room_y / resolution))),
      obstacles_(&obstacles),
      free_(static_cast<size_t>(nx_ * ny_), 0) {
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix)
      free_[static_cast<size_t>(index(ix, iy))] = clearance_at(centre(ix, iy)) >= clearance_;
  region_.assign(free_.size(), -1);
  int label = 0;
  std::vector<int> stack;
  for (int c0 = 0; c0 < nx_ * ny_; ++c0) {
    if (!free_[static_cast<size_t>(c0)] || region_[static_cast<size_t>(c0)] >= 0) continue;
    size_t cells = 0;
    stack.push_back(c0);
    region_[static_cast<size_t>(c0)] = label;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      ++cells;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c % nx_ + dx, y = c / nx_ + dy;
          if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
          const auto n = static_cast<size_t>(index(x, y));
          if (!free_[n] || region_[n] >= 0) continue;
          region_[n] = label;
          stack.push_back(static_cast<int>(n));
        }
    }
    if (cells > largest_cells_) largest_cells_ = cells, largest_ = label;
    ++label;
  }
}

double FreeSpace::largest_region_share() const {
  return static_cast<double>(largest_cells_) / static_cast<double>(free_.size());
}

std::pair<int, int> FreeSpace::cell(const Vec2& p) const {
  return {std::clamp(static_cast<int>(std::floor((p.x() + room_x_ / 2) / res_)), 0, nx_ - 1),
          std::clamp(static_cast<int>(std::floor((p.y() + room_y_ / 2) / res_)), 0, ny_ - 1)};
}

Vec2 FreeSpace::centre(int ix, int iy) const {
  return {-room_x_ / 2 + (ix + 0.5) * res_, -room_y_ / 2 + (iy + 0.5) * res_};
}

double FreeSpace::clearance_at(const Vec2& p) const {
  const double wall = std::min(room_x_ / 2 - std::abs(p.x()), room_y_ / 2 - std::abs(p.y()));
  return std::min(wall, nearest_obstacle(*obstacles_, p));
}

bool FreeSpace::free(const Vec2& p) const {
  if (std::abs(p.x()) >= room_x_ / 2 || std::abs(p.y()) >= room_y_ / 2) return false;
  const auto [ix, iy] = cell(p);
  return free_[static_cast<size_t>(index(ix, iy))] != 0;
}

bool FreeSpace::segment_free(const Vec2& a, const Vec2& b) const {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * res_))));
  for (int k = 0; k <= n; ++k)
    if (!free(a + (b - a) * (static_cast<double>(k) / n))) return false;
  return true;
}

std::optional<std::vector<Vec2>> FreeSpace::plan(const Vec2& a, const Vec2& b) const {
  if (!free(a) || !free(b)) return std::nullopt;
  if (segment_free(a, b)) return std::vector<Vec2>{a, b};
  const auto [ax, ay] = cell(a);
  const auto [bx, by] = cell(b);
  const int start = index(ax, ay), goal = index(bx, by);
  std::vector<double> g(free_.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(free_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int gx = bx, gy = by;  // structured bindings cannot be captured in C++17 (clang)
  auto h = [&](int c) { return std::hypot(c % nx_ - gx, c / nx_ - gy); };
  g[static_cast<size_t>(start)] = 0;
  open.push({h(start), start});
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    if (c == goal) break;
    if (f > g[static_cast<size_t>(c)] + h(c) + 1e-9) continue;
    const int cx = c % nx_, cy = c / nx_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
        const int n = index(x, y);
        if (!free_[static_cast<size_t>(n)] && n != goal) continue;
        const double ng = g[static_cast<size_t>(c)] + std::hypot(dx, dy);
        if (ng < g[static_cast<size_t>(n)]) {
          g[static_cast<size_t>(n)] = ng;
          parent[static_cast<size_t>(n)] = c;
          open.push({ng + h(n), n});
        }
      }
  }
  if (parent[static_cast<size_t>(goal)] < 0 && goal != start) return std::nullopt;
  std::vector<Vec2> cells;
  for (int c = goal; c != start; c = parent[static_cast<size_t>(c)])
    cells.push_back(centre(c % nx_, c / nx_));
  cells.push_back(centre(ax, ay));  // a to its own cell's centre stays in that cell: a diagonal
  std::reverse(cells.begin(), cells.end());  // first step from a off-centre start may cut a blocked corner
  // Line of sight: from each kept point, jump to the farthest cell still visible.
  std::vector<Vec2> path{a};
  cells.push_back(b);
  size_t i = 0;
  while (i < cells.size()) {
    size_t j = cells.size() - 1;
    while (j > i && !segment_free(path.back(), cells[j])) --j;
    if (!segment_free(path.back(), cells[j])) return std::nullopt;  // cannot happen: neighbours' centres see each other
    path.push_back(cells[j]);
    i = j + 1;
  }
  return path;
}

std::optional<Vec2> FreeSpace::random_free(sim::Rng& rng, double margin) const {
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const Vec2 p(rng.uniform(-room_x_ / 2, room_x_ / 2), rng.uniform(-room_y_ / 2, room_y_ / 2));
    const auto [ix, iy] = cell(p);
    if (region_[static_cast<size_t>(index(ix, iy))] == largest_ && clearance_at(p) >= clearance_ + margin)
      return p;
  }
  return std::nullopt;
}

}  // namespace storm::scenarios
