#pragma once
// LV-DOT's configuration: the keys and defaults of the original's own parameter file
// (Zhefan-Xu/LV-DOT at 449bf2c, onboard_detector/cfg/detector_param.yaml), read under the same
// names, so a detector_param.yaml's detector keys carry over into a `lvdot:` section. What the
// original takes from ROS topics and its sensor keys (the depth image, its intrinsics and
// `body_to_camera_depth`, the colour camera's, the poses) comes from each frame here: its camera
// observation and its sensor pose. Two keys are ours (marked): the seed of the random thinning
// and the timer ticks per scan.
#include <array>
#include <cstdint>

namespace storm::detector::lvdot {

struct Config {
  // System
  double time_step = 0.033;  // s, the period of the four timers (detection, LiDAR detection, tracking, classification)
  // The body's pose is the LiDAR's times the inverse of this (row-major 4x4); only the association
  // features' relative position reads the body's.
  std::array<double, 16> body_to_lidar{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.15, 0, 0, 0, 1};
  // Depth camera (the image, intrinsics and pose come with the frame)
  double depth_scale_factor = 1000;  // depth units per metre of the 16-bit image
  double depth_min_value = 0.5;      // m
  double depth_max_value = 5.0;      // m (also the UV detector's range and the raycast length)
  int depth_filter_margin = 10;      // px left out along the border
  int depth_skip_pixel = 2;          // px: every n-th row and column
  // DBSCAN common
  double ground_height = 0.2;  // m, world: points below are the floor
  double roof_height = 2.0;    // m, world: points above are the roof
  // DBSCAN of the depth points
  int voxel_occupied_thresh = 5;              // points that make a 0.1 m voxel occupied
  int dbscan_min_points_cluster = 20;         // points in a core point's neighbourhood (itself included)
  double dbscan_search_range_epsilon = 0.05;  // compared with SQUARED distances (m^2), as the original does
  // DBSCAN of the LiDAR points
  int lidar_DBSCAN_min_points = 10;
  double lidar_DBSCAN_epsilon = 0.05;  // m^2, squared distances as above: 0.224 m
  int downsample_threshold = 3500;     // points above which the voxel grid runs (and grows x1.1)
  int gaussian_downsample_rate = 6;    // m, sigma of the random thinning exp(-d^2 / (2 sigma^2)) (an integer)
  // LiDAR-visual fusion
  double filtering_BBox_IOU_threshold = 0.2;
  // Tracking and data association
  double max_match_range = 0.5;      // m
  double max_size_diff_range = 0.5;  // m
  std::array<double, 9> feature_weight{3.0, 3.0, 0.1, 0.5, 0.5, 0.05, 0, 0, 0};
  int history_size = 100;                   // entries of a track's history
  int fix_size_history_threshold = 10;      // entries before a box's size is held
  double fix_size_dimension_threshold = 0.4;  // share of change below which it is held
  // P0, Q (pos, vel, acc), R (pos, vel, acc)
  std::array<double, 7> kalman_filter_param{0.25, 0.01, 0.05, 0.05, 0.04, 0.3, 0.6};
  int kalman_filter_averaging_frames = 10;
  // Classification
  int frame_skip = 5;  // history entries (ticks) between the clouds compared
  double dynamic_velocity_threshold = 0.2;  // m/s
  double dynamic_voting_threshold = 0.8;
  int frames_force_dynamic = 10;
  int frames_force_dynamic_check_range = 30;
  int dynamic_consistency_threshold = 15;
  // Constrain size
  bool target_constrain_size = true;
  std::array<double, 3> target_object_size{0.5, 0.5, 1.5};
  std::array<double, 3> max_object_size{3.0, 3.0, 2.0};
  // Ours
  uint32_t random_seed = 1;  // the thinning's generator (glibc rand()'s sequence from this seed; 1: an unseeded rand())
  int ticks = 0;             // timer ticks per scan; 0: every tick of the time_step clock in the scan's period
  // The ROS node's visualisation (visCB's publishLidarClusters) reseeds rand() with each LiDAR
  // cluster's id and draws its colour on every tick, so the node's thinning runs on another
  // sequence than the exec: reference's; true reproduces the node's.
  bool visualisation_reseeds_rand = false;
  /// Throws std::invalid_argument naming the key and what is allowed.
  void validate() const;
};

}  // namespace storm::detector::lvdot
