#pragma once
// One frame's detections scored against its ground truth (harness/README.md, "Scoring"): both
// scorings into the detector's curves, the paper's matching into the recall breakdowns and the
// frames.csv rows, and a cause for every miss at 0.5 m and every false positive (the paper's):
//   misses:  not_warm     the job began under kWarmUp s ago: the occupancy grid is still learning
//            occluded     no return on the actor in this scan
//            few_returns  fewer than kFewReturns returns (Dynablox's smallest cluster)
//            merged_mover the nearest detection (within 1 m) is another mover's too: matched to
//                         it, or its box holds that mover's marker
//            merged_static the nearest detection's box reaches into a static obstacle, or there
//                         is none within 1 m while the actor is within kNearStatic of one
//            displaced    a detection within 1 m, but not within 0.5 m
//            other
//   false positives (detections that belong to no moving object):
//            split        within 2 m of a mover's marker
//            trail        within 1 m of where a mover's marker was in the last kTrailWindow s
//            static       within kNearStatic of a static obstacle or a wall
//            other
// Causes are tested in that order; the first that holds is the one given.
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "harness/run.hpp"
#include "harness/source.hpp"

namespace storm::harness {

constexpr double kCauseDist = 0.5;     // m: the DistThresh misses are explained at
constexpr double kWarmUp = 3.0;        // s from the job's first frame
constexpr uint32_t kFewReturns = 20;   // returns
constexpr double kNearStatic = 0.25;   // m
constexpr double kTrailWindow = 3.0;   // s
constexpr double kSplitRadius = 2.0;   // m

/// Where the movers' markers were in the last kTrailWindow seconds (for the trail cause).
class MarkerHistory {
 public:
  void add(double stamp, const std::vector<TruthObject>& present);
  /// Whether some marker was within `r` (ground plane) of `p` in (stamp - kTrailWindow, stamp).
  [[nodiscard]] bool near_past(const Eigen::Vector3d& p, double stamp, double r) const;

 private:
  std::deque<std::pair<double, std::vector<Eigen::Vector3d>>> past_;
};

/// What a frame is scored with, shared by every detector of the job.
struct FrameTruth {
  uint64_t frame = 0;
  double stamp = 0, since_start = 0;     // s; since the job's first frame
  std::vector<TruthObject> present;      // every actor in the world at the stamp
  std::vector<size_t> truth;             // those that count as ground truth (indices into present)
  const std::vector<ObstacleFootprint>* obstacles = nullptr;
  const MarkerHistory* history = nullptr;
  double sensor_speed = 0;  // m/s, the sensor's own, over the frame (true pose track)
};

/// recall bins under construction: attribute -> bin -> counts
using BinMap = std::map<std::string, std::map<std::string, BinCounts>>;

/// Adds one scored frame of one detector to `r` (curves, rows, causes) and `bins`.
void score_frame(const FrameTruth& f, const std::vector<detector::Track>& tracks, DetectorResult& r, BinMap& bins);

/// The `n` longest episodes in `rows` (frames.csv rows of one detector): consecutive frames (gaps of
/// up to 2 frames) in which one truth is missed for one cause, or one detection id is false for one
/// cause; longest first, ties by first frame.
std::vector<DetectorResult::Episode> worst_episodes(const std::vector<FrameRow>& rows, size_t n);


}  // namespace storm::harness
