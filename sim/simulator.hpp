#pragma once
// The Mid-360 simulator: casts every firing of a frame from the sensor pose at its own time into
// the world as it is at that time, and applies the sensor's noise.
#include <cstdint>
#include <vector>

#include "sim/mid360.hpp"
#include "sim/scan.hpp"
#include "sim/world.hpp"

namespace storm::sim {

/// Where the sensor is: a platform trajectory and the sensor's mount on it.
struct SensorRig {
  TrajectoryPtr platform;  // T_world_platform(t)
  Pose T_platform_sensor = Pose::Identity();
  [[nodiscard]] Pose pose(double t) const { return platform->pose(t) * T_platform_sensor; }
};

/// Odometry as a LiDAR-inertial state estimator gives it (sim/README.md, "Odometry"): per scan,
/// the true pose of `latency` seconds ago, moved by a drift that grows with the distance flown
/// (a fixed horizontal direction per run, and a heading drift) and by white noise drawn once per
/// scan; within the scan the estimator's track follows the true relative motion (IMU
/// propagation). Off (exact): the detectors get the true poses.
struct OdometryModel {
  bool estimated = false;
  double position_sigma = 0.0;  // m per axis, per scan
  double yaw_sigma = 0.0;       // rad, per scan
  double drift = 0.0;           // m per m flown
  double yaw_drift = 0.0;       // rad per m flown
  double latency = 0.0;         // s
};

struct SimulatorConfig {
  Mid360Config sensor;
  uint64_t seed = 0;
  double velocity_sigma = 0.0;  // m/s, 1 sigma, added to the odometry's v_body
  OdometryModel odometry;
  int pose_samples = 101;       // sensor poses per frame (1 ms apart at 10 Hz), >= 2
};

/// Where the last scan's time went, ms of wall time on the calling thread.
struct SimTiming {
  double prepare_ms = 0;  // moving parts placed, sensor poses, rays and noise drawn
  double motion_ms = 0;   // of which: moving parts placed (poses at the motion steps, Embree commit)
  double cast_ms = 0;     // Embree
  double points_ms = 0;   // returns, odometry, ground truth
};

class Simulator {
 public:
  /// Throws std::invalid_argument on bad configuration.
  Simulator(World& world, SensorRig rig, const SimulatorConfig& config);

  /// Frame k covers firings k*N .. k*N + N - 1 (N = points per frame), the first at k / frame_rate.
  Scan scan(uint64_t frame);
  /// Time of frame k's first and last firing (its stamp).
  [[nodiscard]] double frame_start(uint64_t frame) const;
  [[nodiscard]] double frame_stamp(uint64_t frame) const;
  /// Throws std::out_of_range naming the trajectory when any trajectory (sensor or body part)
  /// does not cover frames 0 .. frames - 1, i.e. [0, frame_stamp(frames - 1)]: call before
  /// writing anything.
  void check_covers(uint64_t frames) const;

  [[nodiscard]] const SimulatorConfig& config() const { return config_; }
  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] const SimTiming& last_timing() const { return timing_; }
  /// Distance from a box to the nearest obstacle (statics with a footprint): horizontal gap
  /// between the footprints, combined with the height above the obstacle's top; inf if none.
  [[nodiscard]] double proximity(const Aabb& box) const;

  /// Path length of the sensor over [0, t] (10 ms steps), for the odometry's drift.
  [[nodiscard]] double distance_flown(double t) const;

 private:
  void prepare_rays(Scan& out, uint64_t frame);
  void add_odometry(Scan& out, uint64_t frame) const;
  void add_truth(Scan& out, const std::vector<uint32_t>& returns) const;
  World& world_;
  SensorRig rig_;
  SimulatorConfig config_;
  mutable std::vector<double> flown_;  // distance_flown at 0, 10 ms, 20 ms, ...
  Vec3 drift_dir_ = Vec3::UnitX();     // estimated odometry: the run's horizontal drift direction
  double drift_turn_ = 1.0;            // ... and its heading drift's sense
  Mid360Pattern pattern_;
  std::vector<Ray> rays_;  // reused across frames
  std::vector<RayHit> hits_;
  std::vector<Ray> rim_rays_;  // with beam_divergence: one ray at each footprint's rim
  std::vector<RayHit> rim_hits_;
  std::vector<float> mix_share_;  // ... and the far echo's share of a merged return
  std::vector<float> range_noise_;
  std::vector<uint8_t> dropped_;
  SimTiming timing_;
};

}  // namespace storm::sim
