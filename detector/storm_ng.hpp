#pragma once
// STORM NG: the OGM pipeline alone (MOS -> clustering -> Algorithm 1 with 3D detections only),
// the paper's "STORM without GridNet" and the base the full STORM adds GridNet's 2D cells to.
#include <functional>
#include <string>
#include <vector>

#include "detector/clustering.hpp"
#include "detector/frame.hpp"
#include "detector/motion_segmenter.hpp"
#include "detector/tracker.hpp"

namespace storm::detector {

struct StormNgConfig {
  MosConfig mos;
  bool grow = true;  // clusters grown one voxel past the dynamic points (as Dynablox's)
  ClusterConfig cluster;
  TrackerConfig tracker;
};

/// Per-stage wall time of the last frame, ms (the paper's Table III rows).
struct StageTimes {
  double preprocess = 0, mos = 0, clustering = 0, fusion = 0;
  double gridnet = 0;  // beside the OGM pipeline, in its own thread: not part of total()
  [[nodiscard]] double total() const { return preprocess + mos + clustering + fusion; }
};

class StormNg {
 public:
  explicit StormNg(const StormNgConfig& config = {});
  std::vector<Track> process(const Frame& frame);
  /// The same, with Algorithm 1's second loop fed by `detections_2d` (called after clustering,
  /// so a GridNet running beside the MOS has until then; its wait counts as fusion time).
  std::vector<Track> process(const Frame& frame,
                             const std::function<std::vector<Eigen::Vector2d>()>& detections_2d);
  [[nodiscard]] const StageTimes& last_times() const { return times_; }
  /// The last frame's points called dynamic (world frame, the clusters' seeds grown), for views.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& dynamic_points() const { return dynamic_; }
  StageTimes& mutable_times() { return times_; }
  [[nodiscard]] const InputWarnings& warnings() const { return mos_.warnings(); }
  [[nodiscard]] static std::string name() { return "storm-ng"; }

 private:
  StormNgConfig config_;
  MotionSegmenter mos_;
  Tracker tracker_;
  StageTimes times_;
  std::vector<Eigen::Vector3d> dynamic_, statics_;  // reused across frames
};

}  // namespace storm::detector
