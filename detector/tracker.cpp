#include "detector/tracker.hpp"

#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::detector {

void TrackerConfig::validate() const {
  ekf.validate();
  if (!(gate > 0 && gate <= 5))
    throw std::invalid_argument(fmt::format("tracker.gate = {}: allowed (0, 5] m", gate));
  if (confirm_hits < 1)
    throw std::invalid_argument(fmt::format("tracker.confirm_hits = {}: allowed >= 1", confirm_hits));
  if (!(max_2d_only >= 0 && max_2d_only <= 60))
    throw std::invalid_argument(fmt::format("tracker.max_2d_only = {}: allowed 0 .. 60 s", max_2d_only));
  if (!(explain_radius >= 0 && explain_radius <= 5))
    throw std::invalid_argument(fmt::format("tracker.explain_radius = {}: allowed 0 .. 5 m", explain_radius));
  if (!(max_coast >= 0 && max_coast <= 10))
    throw std::invalid_argument(fmt::format("tracker.max_coast = {}: allowed 0 .. 10 s", max_coast));
}

Tracker::Tracker(const TrackerConfig& config) : config_(config) { config_.validate(); }

// Ours: a cell a 3D detection already explains recovers nothing, so that a person's one blob
// cannot keep a duplicate track alive beside the person's own. "Explains" is nearer than the gate
// (explain_radius), so that a person's blob 0.55-0.75 m from another person's cluster can still
// recover the person's own track.
bool Tracker::explained(const std::vector<Detection>& det3, const Eigen::Vector2d& s2) const {
  if (!config_.explained_2d) return false;
  const double near = config_.explain_radius > 0 ? config_.explain_radius : config_.gate;
  for (const auto& d : det3)
    if ((d.centroid.head<2>() - s2).norm() < near) return true;
  return false;
}

std::vector<Track> Tracker::step(double stamp, const std::vector<Detection>& det3,
                                 const std::vector<Eigen::Vector2d>& det2) {
  for (auto& k : tracks_) k.assigned = false;
  std::vector<Track> out;
  auto report = [&](Estimate& k, Source source) {
    k.hits++;
    k.last_measured = stamp;
    if (k.hits < config_.confirm_hits) return;
    out.push_back({k.id, k.ekf.position(), k.ekf.velocity(), k.box_min, k.box_max, source});
  };
  auto advance = [&](Estimate& k) {  // k.predict() to this step
    k.ekf.predict(stamp - k.last_time);
    k.last_time = stamp;
  };
  // Algorithm 1, lines 4-17: each 3D detection takes the closest unassigned estimate in the gate.
  std::vector<bool> used(det3.size(), false);
  for (size_t i = 0; i < det3.size(); ++i) {
    Estimate* best = nullptr;
    double d_min = config_.gate;
    for (auto& k : tracks_) {
      if (k.assigned) continue;
      const double d = (det3[i].centroid - k.last_position).norm();
      if (d < d_min) d_min = d, best = &k;
    }
    if (!best) continue;
    used[i] = true;
    best->assigned = true;
    advance(*best);
    best->ekf.update(det3[i].centroid);
    best->box_min = det3[i].min;
    best->box_max = det3[i].max;
    best->last_3d = stamp;
    report(*best, Source::detection_3d);
  }
  // Lines 18-31: 2D detections recover estimates without a 3D one, z from the estimate (eq. 8).
  for (const auto& s2 : det2) {
    if (explained(det3, s2)) continue;
    Estimate* best = nullptr;
    double d_min = config_.gate;
    for (auto& k : tracks_) {
      if (k.assigned || k.hits < config_.confirm_hits || k.ekf.velocity().norm() < config_.min_speed_2d)
        continue;
      const double d = (s2 - k.last_position.head<2>()).norm();
      if (d < d_min) d_min = d, best = &k;
    }
    if (!best) continue;
    best->assigned = true;
    const double z = best->last_position.z();
    advance(*best);
    best->ekf.update(Eigen::Vector3d(s2.x(), s2.y(), z));
    report(*best, Source::recovered_2d);
  }
  // Unmeasured estimates coast; stale ones die; unassigned 3D detections start new ones.
  std::vector<Estimate> kept;
  for (auto& k : tracks_) {
    if (!k.assigned) advance(k);
    if (stamp - k.last_measured <= config_.max_coast + 1e-9 &&
        stamp - k.last_3d <= config_.max_2d_only + 1e-9) {
      if (!k.assigned && config_.report_coasting && k.hits >= config_.confirm_hits)
        out.push_back({k.id, k.ekf.position(), k.ekf.velocity(), k.box_min, k.box_max, Source::predicted});
      kept.push_back(std::move(k));
    }
  }
  tracks_ = std::move(kept);
  for (size_t i = 0; i < det3.size(); ++i) {
    if (used[i]) continue;
    Estimate k{
        next_id_++, DubinsEkf(config_.ekf), det3[i].centroid, stamp, stamp, 0, stamp, true, det3[i].min,
        det3[i].max};
    k.ekf.init(det3[i].centroid);
    report(k, Source::detection_3d);
    tracks_.push_back(std::move(k));
  }
  for (auto& k : tracks_) k.last_position = k.ekf.position();
  return out;
}

}  // namespace storm::detector
