#pragma once
// Dynablox's clustering (clustering.cpp): from each occupied ever-free voxel, grow through the
// neighbouring voxels that hold points of this scan; ever-free ones keep the growth going, the
// others join as a one-voxel shell (two with grow_clusters_twice). A cluster's points are all the
// scan's points in its voxels; its box spans its voxels. Clusters whose voxels come within
// min_cluster_separation merge (the first takes the second's points, its voxels and box stay its
// own, as in the original), then clusters are kept by point count and box diagonal.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "detector/dynablox/config.hpp"
#include "detector/dynablox/tsdf_layer.hpp"

namespace storm::detector::dynablox {

struct Cluster {
  std::vector<uint32_t> points;          // indices into the scan
  std::vector<Eigen::Vector3f> voxels;   // centres of its voxels
  Eigen::Vector3f min = Eigen::Vector3f::Zero(), max = Eigen::Vector3f::Zero();  // box
  int id = -1, track_length = 0;
};

/// The scan's points per occupied voxel: global voxel key -> [begin, end) into `order`.
struct PointMap {
  std::vector<uint32_t> order;  // point indices grouped by voxel
  std::unordered_map<int64_t, std::pair<uint32_t, uint32_t>> voxels;
  static int64_t key(const Eigen::Vector3i& g) {
    constexpr int64_t kOff = 1 << 20;
    return ((g.x() + kOff) << 42) | ((g.y() + kOff) << 21) | (g.z() + kOff);
  }
};

/// Clusters of this scan (frame `frame`), grown from `seeds` (global voxel indices), merged and
/// filtered. `cloud` holds the scan's points in the world frame.
std::vector<Cluster> cluster_scan(TsdfLayer& layer, const PointMap& map, const std::vector<Eigen::Vector3i>& seeds,
                                  int frame, const std::vector<Eigen::Vector3f>& cloud,
                                  const ClusteringConfig& config);

}  // namespace storm::detector::dynablox
