#pragma once
// Dynablox's configuration, with the defaults of its own `default.yaml` (ethz-asl/dynablox at
// 44a1537, dynablox_ros/config/motion_detector/default.yaml, and the voxblox TsdfServer defaults
// it relies on) except where STORM's paper and the Mid-360 set them: 0.2 m voxels (the paper's
// grid) and a range image for the Mid-360 (180 x 53 pixels over +-52 deg, 2 deg per pixel; the
// default describes a 64-beam Ouster). The names are Dynablox's, so its YAML files carry over.
namespace storm::detector::dynablox {

struct TsdfConfig {                 // voxblox: the TSDF layer and its projective integrator
  double voxel_size = 0.2;          // m (Dynablox: 0.2)
  int voxels_per_side = 16;         // per block
  double truncation_distance = 0.4; // m
  double max_weight = 1000;
  double min_ray_length = 0.5;      // m
  double max_ray_length = 20;       // m
  bool use_weight_dropoff = true;   // voxblox's default: weights fall off behind the surface
  int horizontal_resolution = 180;  // range image columns over 360 deg
  int vertical_resolution = 53;     // range image rows over the vertical field of view
  double vertical_fov = 104;        // deg, symmetric about the horizon
};

struct EverFreeConfig {             // dynablox EverFreeIntegrator
  int counter_to_reset = 150;       // frames occupied in a row before ever-free is taken back
  int temporal_buffer = 2;          // frames of gap an occupied streak may have
  int burn_in_period = 5;           // frames unoccupied (with the neighbourhood) before ever-free
  double tsdf_occupancy_threshold = 0.3;  // m: a TSDF distance below it is occupied
  int neighbor_connectivity = 26;
};

struct ClusteringConfig {           // dynablox Clustering
  int min_cluster_size = 20;        // points
  int max_cluster_size = 200000;
  double min_extent = 0;            // m, diagonal of the voxel box
  double max_extent = 200000;
  bool grow_clusters_twice = false;
  double min_cluster_separation = 0.2;  // m: closer clusters merge
  bool check_cluster_separation_exact = false;
  int neighbor_connectivity = 6;
};

struct TrackingConfig {             // dynablox Tracking
  int min_track_duration = 0;       // frames
  double max_tracking_distance = 1; // m
};

struct Config {
  TsdfConfig tsdf;
  EverFreeConfig ever_free;
  ClusteringConfig clustering;
  TrackingConfig tracking;
  /// Throws std::invalid_argument naming the field and what is allowed.
  void validate() const;
};

}  // namespace storm::detector::dynablox
