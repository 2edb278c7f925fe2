#include "detector/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <tuple>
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
  if (start_2d < 0 || start_2d > 20)
    throw std::invalid_argument(fmt::format("tracker.start_2d = {}: allowed 0 .. 20 steps", start_2d));
  if (!(start_2d_move >= 0 && start_2d_move <= 5))
    throw std::invalid_argument(fmt::format("tracker.start_2d_move = {}: allowed 0 .. 5 m", start_2d_move));
  if (!(max_coast >= 0 && max_coast <= 10))
    throw std::invalid_argument(fmt::format("tracker.max_coast = {}: allowed 0 .. 10 s", max_coast));
}

Tracker::Tracker(const TrackerConfig& config) : config_(config) { config_.validate(); }

// Ours: a 2D detection a 3D detection explains recovers nothing, so that a person's own blob cannot
// revive a duplicate track beside the person's new one.
std::vector<bool> Tracker::explained_2d(const std::vector<Detection>& det3,
                                        const std::vector<Detection2d>& det2) const {
  std::vector<bool> out(det2.size(), false);
  if (config_.explain_2d == TrackerConfig::Explain::none) return out;
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < det3.size(); ++i)
    for (size_t j = 0; j < det2.size(); ++j) {
      const double d = (det3[i].centroid.head<2>() - det2[j].xy).norm();
      if (d < (config_.explain_radius > 0 ? config_.explain_radius : config_.gate)) pairs.emplace_back(d, i, j);
    }
  if (config_.explain_2d == TrackerConfig::Explain::gate) {
    for (const auto& [d, i, j] : pairs) out[j] = true;
    return out;
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> det_used(det3.size(), false);
  for (const auto& [d, i, j] : pairs) {
    if (det_used[i] || out[j]) continue;
    det_used[i] = out[j] = true;
  }
  return out;
}

std::vector<Track> Tracker::step(double stamp, const std::vector<Detection>& det3,
                                 const std::vector<Detection2d>& det2) {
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
  std::vector<bool> taken = explained_2d(det3, det2);  // explained, then also the ones used
  for (size_t j = 0; j < det2.size(); ++j) {
    if (taken[j]) continue;
    const Eigen::Vector2d& s2 = det2[j].xy;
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
    taken[j] = true;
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
        stamp - k.last_3d <= config_.max_2d_only + 1e-9)
      kept.push_back(std::move(k));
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
  if (std::getenv("STORM_TRACE_2D")) {  // TEMP debugging
    for (const auto& k : tracks_) fprintf(stderr, "TK %.3f %u %.3f %.3f %d %d %.2f %.2f\n", stamp, k.id, k.ekf.position().x(), k.ekf.position().y(), k.hits, int(k.assigned), k.ekf.velocity().norm(), stamp - k.last_3d);
  }
  start_from_2d(stamp, det2, taken, out);
  for (auto& k : tracks_) k.last_position = k.ekf.position();
  return out;
}

}  // namespace storm::detector

namespace storm::detector {

// Ours: free 2D detections chained over consecutive steps; a chain of start_2d that moved at least
// start_2d_move starts a confirmed track, filtered through the chain (so it has a velocity).
void Tracker::start_from_2d(double stamp, const std::vector<Detection2d>& det2, const std::vector<bool>& taken,
                            std::vector<Track>& out) {
  if (config_.start_2d <= 0) return;
  std::vector<std::tuple<double, size_t, size_t>> pairs;  // distance, candidate, detection
  for (size_t c = 0; c < candidates_.size(); ++c)
    for (size_t j = 0; j < det2.size(); ++j) {
      if (taken[j]) continue;
      const double d = (candidates_[c].seen.back().segment<2>(1) - det2[j].xy).norm();
      if (d < config_.gate) pairs.emplace_back(d, c, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> c_used(candidates_.size(), false), d_used(det2.size(), false);
  std::vector<Candidate> next;
  auto sample = [&](size_t j) { return Eigen::Vector4d(stamp, det2[j].xy.x(), det2[j].xy.y(), det2[j].z); };
  for (const auto& [d, c, j] : pairs) {
    if (c_used[c] || d_used[j]) continue;
    c_used[c] = d_used[j] = true;
    Candidate k = std::move(candidates_[c]);
    k.seen.push_back(sample(j));
    if (k.seen.size() > static_cast<size_t>(config_.start_2d)) k.seen.erase(k.seen.begin());
    if (!start_track(k, out)) next.push_back(std::move(k));
  }
  for (size_t j = 0; j < det2.size(); ++j) {
    if (taken[j] || d_used[j]) continue;
    Candidate k{{sample(j)}};
    if (!start_track(k, out)) next.push_back(std::move(k));
  }
  candidates_ = std::move(next);
}

bool Tracker::start_track(const Candidate& k, std::vector<Track>& out) {
  if (k.seen.size() < static_cast<size_t>(config_.start_2d)) return false;
  if ((k.seen.back().segment<2>(1) - k.seen.front().segment<2>(1)).norm() < config_.start_2d_move) return false;
  std::vector<double> z;
  for (const auto& s : k.seen)
    if (std::isfinite(s[3])) z.push_back(s[3]);
  if (z.empty()) return false;  // no return in its cells: no height to start at
  std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
  const double height = z[z.size() / 2];
  const Eigen::Vector4d& first = k.seen.front();
  const double stamp = k.seen.back()[0];
  Estimate e{next_id_++, DubinsEkf(config_.ekf), Eigen::Vector3d(first[1], first[2], height), stamp, stamp,
             config_.confirm_hits, stamp, true, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  e.ekf.init(e.last_position);
  for (size_t i = 1; i < k.seen.size(); ++i) {
    e.ekf.predict(k.seen[i][0] - k.seen[i - 1][0]);
    e.ekf.update(Eigen::Vector3d(k.seen[i][1], k.seen[i][2], height));
  }
  const Eigen::Vector3d half(0.25, 0.25, 0.25);
  e.box_min = e.ekf.position() - half;
  e.box_max = e.ekf.position() + half;
  out.push_back({e.id, e.ekf.position(), e.ekf.velocity(), e.box_min, e.box_max, Source::recovered_2d});
  tracks_.push_back(std::move(e));
  return true;
}

}  // namespace storm::detector
