#pragma once
// From dynamic points to 3D detections (paper, Sec. III-A.1-2): voxel-connectivity clustering of
// the dynamic points, then two filters against LiDAR noise: a cluster-density heuristic (the
// paper's choice over point counts: the noise that large static surfaces leave is sparse) and a
// nearest-neighbour check against the scan's static points. Each surviving cluster is one
// detection: its centroid and bounding box.
#include <vector>

#include <Eigen/Core>

namespace storm::detector {

struct ClusterConfig {
  double voxel = 0.2;  // m: points in the same or touching voxels (26-neighbours) join
  int min_points = 3;
  double min_density = 30.0;  // points per m^3 of the bounding box (each side at least one voxel)
  double nn_radius = 0.2;     // m: a point this close to a static point counts as "touching"
  double max_touching = 0.6;  // a cluster with a larger share of touching points is dropped
  bool nn_check = true;
  // How the check acts: false drops a cluster whose touching share exceeds max_touching; true
  // subtracts each touching point before clustering ("nearest neighbor checks can subtract dynamic
  // points from a moving obstacle when in proximity to a static one", paper Sec. IV-A), so a
  // cluster beside static structure keeps only its free points and may fall under min_points.
  bool nn_subtract = false;
  void validate() const;
};

struct Detection {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  int points = 0;
};

struct ClusterStats {
  int clusters = 0, too_small = 0, too_sparse = 0, touching_static = 0, subtracted = 0;  // subtracted: points
};

/// Voxel-connectivity clusters of `points` (26-neighbours at `voxel`), as lists of point
/// indices, in order of their lowest voxel key (deterministic, independent of point order).
/// Hand-written, not PCL's EuclideanClusterExtraction: sorted voxel keys and a union of touching
/// voxels need no search tree. Measured (tests/bench/compare_pcl.cpp, humans_31, one thread):
/// 0.040 ms against PCL's 1.52 ms with a k-d tree at the touching distance (0.35 m) on the 300
/// points of the moving actors, 4.5 ms against 160 ms on a whole 20k-point scan.
std::vector<std::vector<size_t>> cluster_indices(const std::vector<Eigen::Vector3d>& points, double voxel);

/// Clusters `dynamic` (world frame) into detections, using `statics` for the nearest-neighbour
/// check. Deterministic: clusters come out in order of their lowest voxel key.
std::vector<Detection> cluster_detections(const std::vector<Eigen::Vector3d>& dynamic,
                                          const std::vector<Eigen::Vector3d>& statics,
                                          const ClusterConfig& config, ClusterStats* stats = nullptr);

}  // namespace storm::detector
