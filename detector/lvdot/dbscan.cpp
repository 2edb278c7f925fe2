// The original DBSCAN's labels from a grid of cells one radius wide: a query gathers the 27
// cells around its point, applies the original's distance test to each candidate and sorts the
// hits by index, so every neighbour list is the one the original's scan over all points builds.
#include "detector/lvdot/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "detector/lvdot/grid.hpp"

namespace storm::detector::lvdot {

namespace {

constexpr int kUnclassified = -1;

// The original's calculateDistance: float differences, squared and summed in double.
double distance2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return std::pow(dx, 2) + std::pow(dy, 2) + std::pow(dz, 2);
}

class Grid {
 public:
  Grid(const std::vector<Eigen::Vector3f>& pts, double cell) : pts_(pts), index_(pts, cell) {}
  // Indices within squared distance eps of p, ascending.
  void neighbours(const Eigen::Vector3f& p, double eps, std::vector<int>& out) const {
    out.clear();
    index_.for_near(p, [&](int j) {
      if (distance2(p, pts_[static_cast<size_t>(j)]) <= eps) out.push_back(j);
    });
    std::sort(out.begin(), out.end());
  }

 private:
  const std::vector<Eigen::Vector3f>& pts_;
  CellIndex<Eigen::Vector3f> index_;
};

}  // namespace

std::vector<int> dbscan(const std::vector<Eigen::Vector3f>& points, float eps, int min_points) {
  std::vector<int> label(points.size(), kUnclassified);
  if (points.empty() || !(eps > 0)) return label;
  // A cell at least one radius wide (a hair more, so rounding never hides a neighbour).
  const double radius = std::sqrt(static_cast<double>(eps));
  const Grid grid(points, radius * (1 + 1e-6) + 1e-9);
  const auto need = static_cast<size_t>(std::max(0, min_points));
  std::vector<int> seeds, nb;
  int cluster = 1;
  for (size_t i = 0; i < points.size(); ++i) {
    if (label[i] != kUnclassified) continue;
    const Eigen::Vector3f p = points[i];
    grid.neighbours(p, eps, seeds);
    if (seeds.size() < need) continue;  // the original marks a copy as noise: the point stays unlabelled
    size_t core = 0;
    for (size_t s = 0; s < seeds.size(); ++s) {
      label[static_cast<size_t>(seeds[s])] = cluster;
      if (points[static_cast<size_t>(seeds[s])] == p) core = s;  // the last point at p's coordinates
    }
    seeds.erase(seeds.begin() + static_cast<std::ptrdiff_t>(core));
    for (size_t s = 0; s < seeds.size(); ++s) {
      grid.neighbours(points[static_cast<size_t>(seeds[s])], eps, nb);
      if (nb.size() < need) continue;
      for (const int k : nb)
        if (label[static_cast<size_t>(k)] == kUnclassified) {
          seeds.push_back(k);
          label[static_cast<size_t>(k)] = cluster;
        }
    }
    ++cluster;
  }
  return label;
}

}  // namespace storm::detector::lvdot
