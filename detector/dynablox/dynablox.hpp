#pragma once
// The original Dynablox (Schmid et al., RA-L 2023; ethz-asl/dynablox at 44a1537 with voxblox's
// projective TSDF integrator), re-implemented on our Frame API, per frame in its order
// (motion_detector.cpp, pointcloudCallback):
//   1. the scan into the world frame with the pose at its stamp (no de-skew, as the original);
//   2. the point map: each point in its voxel, where the voxel's block exists; occupied voxels
//      take this frame's number, and the ever-free ones among them seed the clusters;
//   3. clustering (clustering.hpp) on the ever-free state the previous frames left;
//   4. tracking: clusters take the ids of the previous frame's nearest centroids within 1 m;
//   5. the ever-free pass (ever_free.hpp) over the blocks the last integration touched;
//   6. the scan into the TSDF (projective_integrator.hpp).
// Every cluster tracked for min_track_duration frames is reported: position the mean of its
// points, box its voxels' box, no velocity (Dynablox estimates none).
#include <vector>

#include "detector/dynablox/clustering.hpp"
#include "detector/dynablox/config.hpp"
#include "detector/dynablox/ever_free.hpp"
#include "detector/dynablox/projective_integrator.hpp"
#include "detector/dynablox/tsdf_layer.hpp"
#include "detector/frame.hpp"
#include "detector/storm_ng.hpp"
#include "detector/tracker.hpp"

namespace storm::detector::dynablox {

class Dynablox {
 public:
  explicit Dynablox(const Config& config = {});
  std::vector<Track> process(const Frame& frame);
  [[nodiscard]] const StageTimes& last_times() const { return times_; }
  [[nodiscard]] const InputWarnings& warnings() const { return warnings_; }
  /// The points of the last frame's reported clusters (world frame), for views.
  [[nodiscard]] const std::vector<Vec3>& dynamic_points() const { return dynamic_; }
  [[nodiscard]] const TsdfLayer& layer() const { return layer_; }
  [[nodiscard]] int frames() const { return frame_; }

 private:
  void track(std::vector<Cluster>& clusters, const std::vector<Eigen::Vector3f>& cloud);
  Config config_;
  TsdfLayer layer_;
  ProjectiveIntegrator tsdf_;
  EverFreeIntegrator ever_free_;
  int frame_ = 0;
  double last_stamp_ = -std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3f> prev_centroids_;
  std::vector<int> prev_ids_, prev_lengths_;
  StageTimes times_;
  InputWarnings warnings_;
  std::vector<Vec3> dynamic_;
  std::vector<Eigen::Vector3f> points_C_, cloud_;  // reused
};

}  // namespace storm::detector::dynablox
