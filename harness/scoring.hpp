#pragma once
// Scoring detections against point-mass ground truth, two ways (harness/README.md, "Scoring"):
// - the paper's (STORM, Sec. IV): each actor is the point motion capture tracks (a person's
//   hardhat, a quadcopter's body), distances in the ground plane; a truth is found at DistThresh d
//   when one-to-one greedy matching in ascending distance pairs it within d; a detection is false
//   only when it belongs to no moving object (belongs_to), so precision does not move with d;
// - strict: box centres, 3D distances, the same matching, every unmatched detection false.
// TP, FP and FN are summed over the frames; precision, recall, F1 and the mean position error of
// the true positives follow.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace storm::harness {

struct Counts {
  size_t tp = 0, fp = 0, fn = 0;
  double err_sum = 0;  // m, over the true positives
  /// Detections that are not false: tp in the strict scoring; in the paper's, every detection that
  /// belongs to a moving object. Precision is hits / (hits + fp).
  size_t hits = 0;
  /// Detections that belong to an actor outside truth (out of view): neither true nor false.
  size_t ignored = 0;
  Counts& operator+=(const Counts& o);
};

enum class Scoring { paper, strict };
/// "paper" or "strict"; throws std::invalid_argument naming the allowed values.
Scoring parse_scoring(const std::string& s);
const char* scoring_name(Scoring s);

/// A detection belongs to a moving object (the paper's precision) within this distance of its
/// marker in the ground plane, or inside its box grown by kBelongMargin in x and y.
constexpr double kBelongRadius = 1.0;   // m
constexpr double kBelongMargin = 0.25;  // m

struct ActorExtent {
  Eigen::Vector3d marker = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
};
/// Which actor (index into `actors`, the nearest marker first) the detection at `p` belongs to, or
/// -1 when none.
int belongs_to(const Eigen::Vector3d& p, const std::vector<ActorExtent>& actors);

struct Metrics {
  double precision = 0, recall = 0, f1 = 0, pos_err = 0;  // 0 where undefined (no detections, ...)
  size_t tp = 0, fp = 0, fn = 0, hits = 0, ignored = 0;
};

struct Match {
  size_t truth, detection;
  double distance;
};
/// The one-to-one matching of one frame: pairs in ascending distance (ties: lower truth index,
/// then lower detection index), within `dist`, each truth and detection used once. `planar`:
/// distances in the ground plane (x, y).
std::vector<Match> match_pairs(const std::vector<Eigen::Vector3d>& truth,
                               const std::vector<Eigen::Vector3d>& detections, double dist, bool planar = false);

/// Matches one frame: each pair (truth, detection) in ascending distance, within `dist`, each
/// used once.
Counts match_frame(const std::vector<Eigen::Vector3d>& truth, const std::vector<Eigen::Vector3d>& detections,
                   double dist);
Metrics metrics(const Counts& c);

}  // namespace storm::harness
