#pragma once
// A dense grid of cells over a point set's bounding box, for the radius and nearest-point queries
// of DBSCAN and the vote: the points of the 27 cells around a query, each cell's in index order.
// Cells at least as wide as the query radius make the 27 cells hold every point within it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace storm::detector::lvdot {

template <typename Vec>
class CellIndex {
 public:
  CellIndex(const std::vector<Vec>& pts, double cell) {
    if (pts.empty()) return;
    Eigen::Vector3d lo = pts[0].template cast<double>(), hi = lo;
    for (const auto& p : pts) {
      lo = lo.cwiseMin(p.template cast<double>());
      hi = hi.cwiseMax(p.template cast<double>());
    }
    // Grow the cell until the grid stays small (a wider cell still covers the radius).
    for (;;) {
      for (int a = 0; a < 3; ++a) n_[a] = static_cast<int64_t>(std::floor((hi[a] - lo[a]) / cell)) + 1;
      if (n_[0] * n_[1] * n_[2] <= (int64_t{1} << 22)) break;
      cell *= 2;
    }
    cell_ = cell;
    lo_ = lo;
    start_.assign(static_cast<size_t>(n_[0] * n_[1] * n_[2] + 1), 0);
    std::vector<int64_t> at(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      at[i] = address(coord(pts[i]));
      ++start_[static_cast<size_t>(at[i]) + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(pts.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < pts.size(); ++i) order_[static_cast<size_t>(fill[static_cast<size_t>(at[i])]++)] = static_cast<int>(i);
  }
  [[nodiscard]] double cell() const { return cell_; }
  [[nodiscard]] bool empty() const { return order_.empty(); }
  /// f(i) for every point i in the 27 cells around p.
  template <typename F>
  void for_near(const Vec& p, F&& f) const {
    if (order_.empty()) return;
    const Eigen::Array3i c = coord(p);
    const Eigen::Array3i a = (c - 1).max(0).min(n_.cast<int>() - 1), b = (c + 1).max(0).min(n_.cast<int>() - 1);
    if ((c + 1 < 0).any() || (c - 1 >= n_.cast<int>()).any()) return;
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y) {
        const int64_t row = (int64_t{z} * n_[1] + y) * n_[0];
        const int s = start_[static_cast<size_t>(row + a[0])], e = start_[static_cast<size_t>(row + b[0]) + 1];
        for (int k = s; k < e; ++k) f(order_[static_cast<size_t>(k)]);
      }
  }

 private:
  [[nodiscard]] Eigen::Array3i coord(const Vec& p) const {
    Eigen::Array3i c;
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor((static_cast<double>(p[a]) - lo_[a]) / cell_);
      c[a] = static_cast<int>(std::clamp(v, -2.0, static_cast<double>(n_[a]) + 1));
    }
    return c;
  }
  [[nodiscard]] int64_t address(const Eigen::Array3i& c) const {
    return (int64_t{c[2]} * n_[1] + c[1]) * n_[0] + c[0];
  }
  double cell_ = 1;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  Eigen::Array<int64_t, 3, 1> n_ = Eigen::Array<int64_t, 3, 1>::Zero();
  std::vector<int> start_, order_;
};

}  // namespace storm::detector::lvdot
