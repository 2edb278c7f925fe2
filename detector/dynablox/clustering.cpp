#include "detector/dynablox/clustering.hpp"

#include <algorithm>
#include <limits>

namespace storm::detector::dynablox {

namespace {

// Voxels of one cluster from a seed: a depth-first growth (clustering.cpp, growCluster).
std::vector<Eigen::Vector3i> grow(TsdfLayer& layer, const Eigen::Vector3i& seed, int frame,
                                  const ClusteringConfig& c, const std::vector<Eigen::Vector3i>& neighbours) {
  std::vector<Eigen::Vector3i> result, stack = {seed};
  while (!stack.empty()) {
    const Eigen::Vector3i g = stack.back();
    stack.pop_back();
    TsdfVoxel* v = layer.voxel(g);
    if (!v || v->clustering_processed) continue;
    v->clustering_processed = true;
    result.push_back(g);
    for (const auto& n : neighbours) {
      TsdfVoxel* nv = layer.voxel(g + n);
      if (!nv || nv->clustering_processed || nv->last_lidar_occupied != frame) continue;
      if (nv->ever_free || (v->ever_free && c.grow_clusters_twice)) {
        stack.push_back(g + n);
      } else {  // the shell: joins, does not grow
        nv->clustering_processed = true;
        result.push_back(g + n);
      }
    }
  }
  return result;
}

void voxel_box(Cluster& cl, float voxel_size) {
  cl.min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  cl.max = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  for (const auto& c : cl.voxels) cl.min = cl.min.cwiseMin(c), cl.max = cl.max.cwiseMax(c);
  cl.min.array() -= 0.5f * voxel_size;
  cl.max.array() += 0.5f * voxel_size;
}

void point_box(Cluster& cl, const std::vector<Eigen::Vector3f>& cloud) {
  cl.min = cl.max = cloud[cl.points.front()];
  for (const uint32_t i : cl.points) cl.min = cl.min.cwiseMin(cloud[i]), cl.max = cl.max.cwiseMax(cloud[i]);
}

// Dynablox's box test, as written: its third line compares the z minimum with the other box's
// x maximum (types.h, BoundingBox::intersects). Kept: the original merges by it.
bool boxes_meet(const Cluster& a, const Cluster& b, float margin) {
  if (a.min.x() - margin > b.max.x()) return false;
  if (a.min.y() - margin > b.max.y()) return false;
  if (a.min.z() - margin > b.max.x()) return false;
  if (a.max.x() + margin < b.min.x()) return false;
  if (a.max.y() + margin < b.min.y()) return false;
  if (a.max.z() + margin < b.min.z()) return false;
  return true;
}

bool close(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b, float sep) {
  for (const auto& p : a)
    for (const auto& q : b)
      if ((p - q).norm() <= sep) return true;
  return false;
}

void merge(std::vector<Cluster>& cl, const std::vector<Eigen::Vector3f>& cloud, const ClusteringConfig& c,
           float voxel_size) {
  const auto sep = static_cast<float>(c.min_cluster_separation);
  if (sep <= 0.f || cl.size() < 2) return;
  std::vector<Eigen::Vector3f> pa, pb;
  for (size_t first = 0; first + 1 < cl.size(); ++first) {
    for (size_t second = first + 1; second < cl.size();) {
      bool met = false;
      if (boxes_meet(cl[first], cl[second], sep)) {
        if (c.check_cluster_separation_exact) {
          pa.clear(), pb.clear();
          for (const uint32_t i : cl[first].points) pa.push_back(cloud[i]);
          for (const uint32_t i : cl[second].points) pb.push_back(cloud[i]);
          met = close(pa, pb, sep);
        } else {
          met = close(cl[first].voxels, cl[second].voxels, sep);
        }
      }
      if (!met) {
        ++second;
        continue;
      }
      cl[first].points.insert(cl[first].points.end(), cl[second].points.begin(), cl[second].points.end());
      cl.erase(cl.begin() + static_cast<long>(second));
      if (c.check_cluster_separation_exact) point_box(cl[first], cloud); else voxel_box(cl[first], voxel_size);
    }
  }
}

}  // namespace

std::vector<Cluster> cluster_scan(TsdfLayer& layer, const PointMap& map, const std::vector<Eigen::Vector3i>& seeds,
                                  int frame, const std::vector<Eigen::Vector3f>& cloud, const ClusteringConfig& c) {
  const auto& neighbours = neighbourhood(c.neighbor_connectivity);
  std::vector<Cluster> out;
  for (const auto& seed : seeds) {
    const auto voxels = grow(layer, seed, frame, c, neighbours);
    if (voxels.empty()) continue;
    Cluster cl;
    for (const auto& g : voxels) {
      const auto it = map.voxels.find(PointMap::key(g));
      if (it == map.voxels.end()) continue;
      cl.voxels.push_back(layer.voxel_center(g));
      cl.points.insert(cl.points.end(), map.order.begin() + it->second.first, map.order.begin() + it->second.second);
    }
    if (cl.points.empty()) continue;
    if (c.check_cluster_separation_exact) point_box(cl, cloud); else voxel_box(cl, layer.voxel_size());
    out.push_back(std::move(cl));
  }
  merge(out, cloud, c, layer.voxel_size());
  std::vector<Cluster> kept;
  for (auto& cl : out) {
    const auto n = static_cast<int64_t>(cl.points.size());
    const double extent = (cl.max - cl.min).norm();
    if (n < c.min_cluster_size || n > c.max_cluster_size) continue;
    if (extent < c.min_extent || extent > c.max_extent) continue;
    kept.push_back(std::move(cl));
  }
  return kept;
}

}  // namespace storm::detector::dynablox
