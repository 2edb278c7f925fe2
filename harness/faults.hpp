#pragma once
// Sensor and data faults (a scenario's `faults:`, scenarios/README.md "Faults") applied to what the
// detectors get, as a real Mid-360 rig would deliver it, while the ground truth stays exact:
//   scan_drop      scans lost whole (a burst of lost UDP packets, a driver that fell behind)
//   packet_loss    bursts of `burst` s of firings missing from a scan (lost UDP packets)
//   duplicate      a scan delivered twice; out_of_order: a scan delivered after the next one
//   time_jump      every stamp from `at` on moved by `by` (PTP or NTP stepping the clock)
//   odometry_gap   the pose frozen at its last value (the state estimator stopped publishing)
//   odometry_step  the pose jumps by a translation and yaw and stays so (relocalisation, divergence)
//   odometry_drift the pose drifts at `rate` m/s through the window (and keeps the drift)
//   odometry_noise its noise rises to `sigma`, `yaw_sigma` per scan
//   blinding       the returns of an azimuth sector, or all, gone (a hand, a cable, a leg)
//   dust           `points` spurious returns per scan within `radius` of the sensor
// Each decision is drawn from the scenario's seed, the fault's index and the scan's: the same
// scenario and seed give the same faults.
#include <memory>
#include <random>
#include <vector>

#include "harness/source.hpp"
#include "scenarios/spec.hpp"

namespace storm::harness {

/// How many scans each fault touched (per fault, in the scenario's order).
struct FaultLog {
  std::vector<size_t> scans;
};

class FaultySource final : public FrameSource {
 public:
  FaultySource(std::unique_ptr<FrameSource> inner, std::vector<scenarios::FaultSpec> faults, uint64_t seed);
  [[nodiscard]] uint64_t frames() const override { return inner_->frames(); }
  [[nodiscard]] bool has_truth() const override { return inner_->has_truth(); }
  [[nodiscard]] std::vector<ObstacleFootprint> obstacles() const override { return inner_->obstacles(); }
  SourceFrame get(uint64_t k) override;
  [[nodiscard]] const std::vector<scenarios::FaultSpec>& faults() const { return faults_; }
  [[nodiscard]] const FaultLog& log() const { return log_; }

 private:
  [[nodiscard]] std::mt19937_64 rng(size_t fault, uint64_t k) const;
  void odometry(size_t i, const scenarios::FaultSpec& f, double t, uint64_t k, detector::Frame& frame);
  void points(size_t i, const scenarios::FaultSpec& f, uint64_t k, detector::Frame& frame);
  std::unique_ptr<FrameSource> inner_;
  std::vector<scenarios::FaultSpec> faults_;
  uint64_t seed_;
  FaultLog log_;
  double t_first_ = 0;
  std::vector<std::optional<detector::Pose>> frozen_;  // odometry_gap: the pose it holds
  detector::Pose last_pose_ = detector::Pose::Identity();  // the previous scan's pose, as delivered
  std::optional<detector::Frame> held_;                // out_of_order: delivered after the next scan
};

/// Whether scan time t (s from the first scan's start) is in a fault's window: [at, at + duration]
/// (an instant: from at on).
bool in_window(const scenarios::FaultSpec& f, double t);

}  // namespace storm::harness

namespace storm::harness {

/// What each fault cost each detector, from their frames' counts (FaultEffect). The fault-free
/// frames (outside every window and the 2 s after it; 5 s after an instant) give the baseline.
std::vector<FaultResult> score_faults(const std::vector<scenarios::FaultSpec>& faults, const FaultLog& log,
                                      const std::vector<DetectorResult>& detectors);

}  // namespace storm::harness
