#pragma once
// STORM's moving-object segmentation (paper, Sec. III-A.1): free space from every ray, and a point
// is dynamic when it falls into a voxel that has been free space (f = 1) while it is occupied.
#include <limits>
#include <optional>
#include <vector>

#include "detector/frame.hpp"
#include "detector/occupancy_grid.hpp"

namespace storm::detector {

struct MosConfig {
  GridConfig grid;
  double tau_u = 1.0;           // s unoccupied (and no neighbour occupied) before a voxel is free space
  double tau_o = 0.5;           // s occupied before a free voxel stops being free (something parked)
  double free_margin = 0.3;     // m before each point where the ray stops marking free (range noise)
  double min_range = 0.3;       // m: nearer points are the sensor's own platform
  double max_range = 11.0;      // m: farther points are ignored (the grid's reach)
  bool static_spreads = false;  // a voxel that stops being free takes its 26 neighbours along (Dynablox)
  /// A voxel becomes free space only once each of its 26 neighbours has been observed (a ray
  /// crossed it or a point fell in it) at least once: the voxels beside a surface that the sensor
  /// has only seen edge-on border the never-observed inside of the solid, and stay not free until
  /// it is seen (Dynablox's rule; without it a moving sensor finds "dynamic" surfaces wherever a
  /// face it saw edge-on turns towards it).
  bool observed_neighbours = true;
  /// A scan that only blocks a voxel (a point beside it, none in it) does not end its occupied
  /// streak: a surface seen at a slant that returns a point in every other scan stays occupied
  /// for tau_o and stops being free, instead of starting its streak over each time (and showing
  /// "dynamic" points for ever wherever a moving sensor first saw it).
  bool blocked_keeps_occupied = true;
  /// Rays within edge_guard of the sensor's vertical field of view (fov_min .. fov_max, sensor
  /// frame) stop marking free space edge_margin short of their point, not free_margin: where such
  /// a ray grazes a surface (the floor, seen from above at the -7 deg edge) it crosses voxels just
  /// in front of its end that lie beside the unseen region below the edge, where no point can
  /// fall and keep them from turning free; a tilt of the platform then shows "dynamic" floor.
  double fov_min_deg = -7.0, fov_max_deg = 52.0;
  double edge_guard_deg = 3.0;
  double edge_margin = 11.0;  // m (the grid's reach: such rays carve nothing)
  /// Ours, not the paper's (which assumes odometry without jumps): a pose that moved between two
  /// scans by more than pose_jump m, or turned by more than pose_jump_yaw deg, beyond what the
  /// previous two scans' motion predicts (constant velocity) is a jump of the odometry (a
  /// relocalisation, an estimator that diverged), not motion: the grid, built in the old frame,
  /// would call the whole room moving until tau_u passed. With pose_jump_reanchor the grid is
  /// moved by the jump (the new pose against the predicted one: what the sensor saw stays where it
  /// was relative to the sensor, resampled at the nearest voxel), else started afresh at the new
  /// pose (blind to motion until tau_u has passed again); afresh also where the prediction is not
  /// to be trusted (a scan rejected since the last one used, or a gap of more than 2.5 scan
  /// periods: a clock that stepped, scans lost); the jump is counted (warnings). A jump
  /// must also be 4 x the recent RMS of those prediction errors: a noisy estimate is not a jump.
  /// 0: never. A 5 m/s flight at 8 m/s^2 changes its motion per 0.1 s scan by 0.08 m.
  /// The heading check is off by default: the simulator's `heading: path` flights turn 90 deg
  /// within one scan where a loop closes (platform_fast at 15.4 s), which it would call a jump.
  double pose_jump = 0.25;     // m
  double pose_jump_yaw = 0.0;  // deg (0: not checked)
  bool pose_jump_reanchor = true;
  void validate() const;
};

struct MosResult {
  std::vector<uint8_t> dynamic;        // per frame point: 1 dynamic, 0 static or ignored
  std::vector<Eigen::Vector3d> world;  // per frame point: de-skewed, world frame
  std::vector<uint8_t> used;           // per frame point: within range and grid
};

/// Splits a MOS result's used points into dynamic and static, world frame. With `grow`, points in
/// voxels touching a dynamic point's voxel count as dynamic too (Dynablox's one-voxel cluster
/// growth: it reaches the parts of an object that the neighbour rule keeps from being free, such
/// as legs near the floor).
void split_points(const MosResult& result, const OccupancyGrid& grid, bool grow,
                  std::vector<Eigen::Vector3d>& dynamic, std::vector<Eigen::Vector3d>& statics);

class MotionSegmenter {
 public:
  explicit MotionSegmenter(const MosConfig& config = {});
  /// Classifies the frame's points, then updates the grid with the frame (Sec. III-A.1). The
  /// result lives in the segmenter (its buffers are reused) until the next call.
  const MosResult& process(const Frame& frame);
  [[nodiscard]] const OccupancyGrid* grid() const { return grid_ ? &*grid_ : nullptr; }
  /// Frames rejected (the result then marks no point used and the grid is untouched) and points
  /// dropped for non-finite coordinates.
  [[nodiscard]] const InputWarnings& warnings() const { return warnings_; }
  /// Whether the last process() call rejected its frame.
  [[nodiscard]] bool last_rejected() const { return last_rejected_; }

 private:
  void traverse_free(const Eigen::Vector3d& from, const Eigen::Vector3d& to, uint32_t mark);
  void mark_occupied(const MosResult& out, uint32_t mark);
  void cast_free(const Frame& frame, const MosResult& out, uint32_t mark);
  void update_voxels(float now, uint32_t mark);
  MosConfig config_;
  std::optional<OccupancyGrid> grid_;
  uint32_t scan_ = 0;
  // What this scan saw of each voxel, as the scan number that last did: kept apart from the voxel
  // states, and together in one 20-byte record a voxel, so that each step of the ray walk (free,
  // touch) and each voxel's update (occ, block, free) reads one cache line, not one per mark.
  struct Marks {
    uint32_t free = 0, occ = 0, block = 0, touch = 0, ray = 0;
  };
  std::vector<Marks> marks_;
  std::vector<Eigen::Vector3i> cell_;  // per frame point: its voxel (used points only)
  std::vector<uint8_t> observed_;  // per voxel: a ray crossed it or a point fell in it, ever
  std::vector<size_t> touched_;  // voxels this scan observed, each once
  MosResult result_;
  std::vector<size_t> unfree_;  // voxels that stopped being free this scan
  /// Whether `frame`'s pose jumped from the last two (pose_jump): then the grid is moved or started
  /// afresh. `after_rejection`: the scan before it was rejected (its prediction is not trusted).
  bool pose_jumped(const Frame& frame, bool after_rejection);
  /// The grid moved by `by` (old world to new), centred on `centre`: each new voxel takes the state
  /// of the old one its centre came from.
  void reanchor(const Pose& by, const Eigen::Vector3d& centre);
  Pose jump_ = Pose::Identity();  // the last jump: the new pose against the predicted one
  bool prediction_trusted_ = true;  // no rejected scan and no gap since the last two poses
  InputWarnings warnings_;
  std::vector<Pose> recent_;       // the last two accepted frames' poses
  std::vector<double> recent_t_;   // and their stamps
  double err2_ = 0, yaw_err2_ = 0;  // running mean square of the constant-velocity prediction's error (m^2, deg^2)
  bool last_rejected_ = false;
  double last_stamp_ = -std::numeric_limits<double>::infinity();
  double epoch_ = 0;  // s: voxel times are float seconds since it (set at the first frame)
  std::vector<Eigen::Vector3d> origin_;  // per point: the sensor's position at its firing time
  void touch(size_t i, uint32_t mark) {
    if (marks_[i].touch != mark) {
      marks_[i].touch = mark;
      touched_.push_back(i);
    }
  }
};

}  // namespace storm::detector
