#pragma once
// Scoring detections against point-mass ground truth, as the paper does with motion capture: per
// frame, one-to-one greedy matching in ascending 3D distance within DistThresh (the nuScenes
// rule); TP, FP and FN summed over the frames; precision, recall, F1 and the mean position error
// of the true positives.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace storm::harness {

struct Counts {
  size_t tp = 0, fp = 0, fn = 0;
  double err_sum = 0;  // m, over the true positives
  Counts& operator+=(const Counts& o);
};

struct Metrics {
  double precision = 0, recall = 0, f1 = 0, pos_err = 0;  // 0 where undefined (no detections, ...)
  size_t tp = 0, fp = 0, fn = 0;
};

struct Match {
  size_t truth, detection;
  double distance;
};
/// The one-to-one matching of one frame: pairs in ascending distance (ties: lower truth index,
/// then lower detection index), within `dist`, each truth and detection used once.
std::vector<Match> match_pairs(const std::vector<Eigen::Vector3d>& truth,
                               const std::vector<Eigen::Vector3d>& detections, double dist);

/// Matches one frame: each pair (truth, detection) in ascending distance, within `dist`, each
/// used once.
Counts match_frame(const std::vector<Eigen::Vector3d>& truth, const std::vector<Eigen::Vector3d>& detections,
                   double dist);
Metrics metrics(const Counts& c);

}  // namespace storm::harness
