#pragma once
// trackingCB (dynamicDetector.cpp: boxAssociation, findBestMatch, kalmanFilterAndUpdateHist):
// each tick's boxes are matched to the last tick's tracks by feature similarity, not one to one;
// a matched box inherits its track's history and filter (two boxes may inherit the same one), an
// unmatched box starts a new track, and a track no box matched is gone. A tick without boxes
// clears every track.
#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Core>

#include "detector/lvdot/config.hpp"
#include "detector/lvdot/types.hpp"

namespace storm::detector::lvdot {

/// The original's kalman_filter with its constant-acceleration matrices: state (x, y, vx, vy,
/// ax, ay), observing all six (the velocity and acceleration by finite differences).
class KalmanFilter {
 public:
  KalmanFilter() = default;
  KalmanFilter(const Box& box, const Config& config);
  void estimate(const Eigen::MatrixXd& z);
  [[nodiscard]] double output(int i) const { return states_(i, 0); }

 private:
  Eigen::MatrixXd states_, A_, H_, P_, Q_, R_;
};

struct Track {
  std::deque<Box> boxes;          // [0] is this tick's
  std::deque<SharedPoints> clouds;  // parallel to boxes
  std::deque<Eigen::Vector3d> centers;
  KalmanFilter filter;
  uint32_t id = 0;  // ours: the original's tracks have none
};

class BoxTracker {
 public:
  /// One tick: `boxes` are the fusion's (filterLVBBoxes), `robot` the body position the
  /// association features are relative to; `fresh` says whether a detection ran since the
  /// last tick (the original's newDetectFlag_).
  void step(const Detections& boxes, const Eigen::Vector3d& robot, bool fresh, const Config& config);
  [[nodiscard]] std::vector<Track>& tracks() { return tracks_; }
  [[nodiscard]] const std::vector<Track>& tracks() const { return tracks_; }

 private:
  [[nodiscard]] std::vector<int> best_match(const Detections& boxes, const Eigen::Vector3d& robot,
                                            const Config& config) const;
  void update(const Detections& boxes, const std::vector<int>& match, const Config& config);
  std::vector<Track> tracks_;
  uint32_t next_id_ = 1;
};

}  // namespace storm::detector::lvdot
