#pragma once
// Tracks from detections (paper, Sec. III-C, Algorithm 1): 3D detections are greedily associated
// with the closest unassigned EKF estimate (distance to its position at the previous step, within
// a tolerance); then 2D detections (GridNet's dynamic cells) recover estimates that got no 3D
// detection, measured as (x_s, y_s, z_k(t-1)) (eq. 8). Unassigned 3D detections start tentative
// tracks, confirmed after a few hits; unmeasured tracks coast (predict only) and die after a timeout.
#include <cstdint>
#include <limits>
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
  // Which 2D detections a 3D detection explains (they recover nothing; ours): none; gate, every one
  // within the gate; nearest, one each, matched greedily in ascending distance within the gate
  // (a person's own blob is explained, a second person's blob beside a merged cluster is not).
  enum class Explain : uint8_t { none, gate, nearest };
  Explain explain_2d = Explain::none;
  double explain_radius = 0;  // m: how near a 3D detection explains a 2D one (0: the gate)
  // Ours, outside Algorithm 1 (which never starts a track from a 2D detection): a 2D detection
  // that neither a 3D detection explains nor a track takes, seen start_2d steps in a row (each
  // within the gate of the last) and moved at least start_2d_move over them, starts a confirmed
  // track at its measured height. 0: never (the paper's Algorithm 1).
  int start_2d = 0;
  double start_2d_move = 0.3;  // m
  void validate() const;
};

enum class Source : uint8_t { detection_3d, recovered_2d };

/// A 2D detection (a GridNet blob): world xy, and the height of the scan's returns in its cells
/// (NaN when none; Algorithm 1 takes z from the track it recovers, eq. 8).
struct Detection2d {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double z = std::numeric_limits<double>::quiet_NaN();
  Detection2d() = default;
  Detection2d(const Eigen::Vector2d& p, double height = std::numeric_limits<double>::quiet_NaN())  // NOLINT
      : xy(p), z(height) {}
};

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
                          const std::vector<Detection2d>& detections_2d = {});
  [[nodiscard]] size_t live_tracks() const { return tracks_.size(); }

 private:
  [[nodiscard]] std::vector<bool> explained_2d(const std::vector<Detection>& det3,
                                             const std::vector<Detection2d>& det2) const;
  void start_from_2d(double stamp, const std::vector<Detection2d>& det2, const std::vector<bool>& taken,
                     std::vector<Track>& out);
  struct Candidate;
  bool start_track(const Candidate& k, std::vector<Track>& out);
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
  struct Candidate {  // a free 2D detection seen in consecutive steps: (stamp, x, y, z)
    std::vector<Eigen::Vector4d> seen;
  };
  std::vector<Candidate> candidates_;
  uint32_t next_id_ = 1;
};

}  // namespace storm::detector
