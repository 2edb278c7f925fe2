#pragma once
// Tracks from detections (paper, Sec. III-C, Algorithm 1): 3D detections are greedily associated
// with the closest unassigned EKF estimate (distance to its position at the previous step, within
// a tolerance); then 2D detections (GridNet's dynamic cells) recover estimates that got no 3D
// detection, measured as (x_s, y_s, z_k(t-1)) (eq. 8). Unassigned 3D detections start tentative
// tracks, confirmed after a few hits; unmeasured tracks coast (predict only) and die after a timeout.
#include <cstdint>
#include <vector>

#include "detector/clustering.hpp"
#include "detector/dubins_ekf.hpp"

namespace storm::detector {

struct TrackerConfig {
  EkfConfig ekf;
  double gate = 0.75;      // m, Algorithm 1's distance tolerance d_min
  int confirm_hits = 3;    // detections before a track is reported
  double max_coast = 0.5;  // s without a measurement before a track is dropped
  // Track life with 2D recoveries (ours; Algorithm 1 leaves it open): 2D cells are offered only to
  // confirmed tracks (confirm_hits 3D detections), and a track kept alive by 2D cells alone dies
  // after max_2d_only s without a 3D detection (a static false cell must not hold a track forever).
  double max_2d_only = 1.0;
  double min_speed_2d = 0.3;  // m/s: a track that does not move is not recovered by 2D cells
  bool explained_2d = false;  // a 2D cell near a 3D detection recovers nothing (storm: true)
  double explain_radius = 0;  // m: how near "near" is (0: the gate; storm: 0.55)
  // A confirmed estimate that no detection measured in this step is reported at its prediction
  // while it coasts (max_coast): Algorithm 1 returns the whole set K, and "the EKF module ...
  // propagates position estimates between timesteps in the absence of measurements" (Sec. IV-A).
  bool report_coasting = false;
  void validate() const;
};

enum class Source : uint8_t { detection_3d, recovered_2d, predicted };

struct Track {
  uint32_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, at the frame stamp
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
  Source source = Source::detection_3d;
};

class Tracker {
 public:
  explicit Tracker(const TrackerConfig& config = {});
  /// One step of Algorithm 1 at time `stamp`. Returns the confirmed tracks measured in this step.
  std::vector<Track> step(double stamp, const std::vector<Detection>& detections_3d,
                          const std::vector<Eigen::Vector2d>& detections_2d = {});
  [[nodiscard]] size_t live_tracks() const { return tracks_.size(); }

 private:
  [[nodiscard]] bool explained(const std::vector<Detection>& det3, const Eigen::Vector2d& s2) const;
  struct Estimate {
    uint32_t id;
    DubinsEkf ekf;
    Eigen::Vector3d last_position;  // k.pos_{t-1}
    double last_time, last_measured;
    int hits = 0;
    double last_3d = 0;  // s, the latest 3D detection
    bool assigned = false;
    Eigen::Vector3d box_min, box_max;
  };
  TrackerConfig config_;
  std::vector<Estimate> tracks_;
  uint32_t next_id_ = 1;
};

}  // namespace storm::detector
