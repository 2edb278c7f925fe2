#include "detector/clustering.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

namespace storm::detector {

void ClusterConfig::validate() const {
  if (!(voxel >= 0.02 && voxel <= 2))
    throw std::invalid_argument(fmt::format("cluster.voxel = {}: allowed 0.02 .. 2 m", voxel));
  if (min_points < 1)
    throw std::invalid_argument(fmt::format("cluster.min_points = {}: allowed >= 1", min_points));
  if (!(min_density >= 0))
    throw std::invalid_argument(fmt::format("cluster.min_density = {}: allowed >= 0", min_density));
  if (!(nn_radius > 0 && nn_radius <= 2))
    throw std::invalid_argument(fmt::format("cluster.nn_radius = {}: allowed (0, 2] m", nn_radius));
  if (!(max_touching >= 0 && max_touching <= 1))
    throw std::invalid_argument(fmt::format("cluster.max_touching = {}: allowed 0 .. 1", max_touching));
}

namespace {

using Key = int64_t;
Key key_of(const Eigen::Vector3i& c) {
  // 21 bits per axis, offset to be positive: +-1 million voxels each way.
  constexpr int64_t kOff = 1 << 20;
  return ((c.x() + kOff) << 42) | ((c.y() + kOff) << 21) | (c.z() + kOff);
}
Eigen::Vector3i cell_of(const Eigen::Vector3d& p, double res) {
  return {static_cast<int>(std::floor(p.x() / res)), static_cast<int>(std::floor(p.y() / res)),
          static_cast<int>(std::floor(p.z() / res))};
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[static_cast<size_t>(a)] != a)
      a = parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    return a;
  }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }
};

}  // namespace

std::vector<std::vector<size_t>> cluster_indices(const std::vector<Eigen::Vector3d>& points, double voxel) {
  // Occupied voxels, in key order so that the result does not depend on the points' order.
  std::vector<std::pair<Key, size_t>> keyed(points.size());
  for (size_t i = 0; i < points.size(); ++i) keyed[i] = {key_of(cell_of(points[i], voxel)), i};
  std::sort(keyed.begin(), keyed.end());
  std::unordered_map<Key, int> voxel_id;
  std::vector<Eigen::Vector3i> voxel_cell;
  std::vector<int> point_voxel(points.size());
  for (const auto& [k, i] : keyed) {
    auto [it, fresh] = voxel_id.emplace(k, static_cast<int>(voxel_cell.size()));
    if (fresh) voxel_cell.push_back(cell_of(points[i], voxel));
    point_voxel[i] = it->second;
  }
  UnionFind uf(voxel_cell.size());
  for (size_t v = 0; v < voxel_cell.size(); ++v)
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = voxel_id.find(key_of(voxel_cell[v] + Eigen::Vector3i(dx, dy, dz)));
          if (it != voxel_id.end()) uf.join(static_cast<int>(v), it->second);
        }
  // Gather the clusters (roots are the lowest voxel id, so the order follows the keys).
  std::unordered_map<int, size_t> cluster_of_root;
  std::vector<std::vector<size_t>> clusters;
  for (const auto& [k, i] : keyed) {
    const int root = uf.find(point_voxel[i]);
    auto [it, fresh] = cluster_of_root.emplace(root, clusters.size());
    if (fresh) clusters.emplace_back();
    clusters[it->second].push_back(i);
  }
  return clusters;
}

std::vector<Detection> cluster_detections(const std::vector<Eigen::Vector3d>& dynamic,
                                          const std::vector<Eigen::Vector3d>& statics,
                                          const ClusterConfig& config, ClusterStats* stats) {
  config.validate();
  ClusterStats st;
  // Static points near any dynamic point, for the nearest-neighbour check.
  std::unordered_map<Key, std::vector<Eigen::Vector3d>> static_cells;
  if (config.nn_check && !dynamic.empty()) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& p : dynamic) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    lo.array() -= config.nn_radius;
    hi.array() += config.nn_radius;
    for (const auto& s : statics)
      if ((s.array() >= lo.array()).all() && (s.array() <= hi.array()).all())
        static_cells[key_of(cell_of(s, config.nn_radius))].push_back(s);
  }
  auto touches_static = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3i c = cell_of(p, config.nn_radius);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = static_cells.find(key_of(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == static_cells.end()) continue;
          for (const auto& s : it->second)
            if ((s - p).squaredNorm() <= config.nn_radius * config.nn_radius) return true;
        }
    return false;
  };
  // Subtracting: the points touching static ones leave before clustering.
  std::vector<Eigen::Vector3d> kept;
  const bool subtract = config.nn_check && config.nn_subtract;
  if (subtract) {
    kept.reserve(dynamic.size());
    for (const auto& p : dynamic)
      if (!touches_static(p)) kept.push_back(p);
      else ++st.subtracted;
  }
  const std::vector<Eigen::Vector3d>& pts = subtract ? kept : dynamic;
  const auto clusters = cluster_indices(pts, config.voxel);
  std::vector<Detection> out;
  for (const auto& members : clusters) {
    ++st.clusters;
    if (static_cast<int>(members.size()) < config.min_points) {
      ++st.too_small;
      continue;
    }
    Detection d;
    d.min = Eigen::Vector3d::Constant(1e300);
    d.max = -d.min;
    for (const size_t i : members) {
      d.centroid += pts[i];
      d.min = d.min.cwiseMin(pts[i]);
      d.max = d.max.cwiseMax(pts[i]);
    }
    d.points = static_cast<int>(members.size());
    d.centroid /= static_cast<double>(members.size());
    const Eigen::Vector3d extent = (d.max - d.min).cwiseMax(config.voxel);
    if (static_cast<double>(members.size()) / extent.prod() < config.min_density) {
      ++st.too_sparse;
      continue;
    }
    if (config.nn_check && !subtract) {
      size_t touching = 0;
      for (const size_t i : members) touching += touches_static(pts[i]);
      if (static_cast<double>(touching) > config.max_touching * static_cast<double>(members.size())) {
        ++st.touching_static;
        continue;
      }
    }
    out.push_back(d);
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace storm::detector
