// classificationCB, rule for rule:
// - a YOLO person is dynamic at once;
// - force dynamic: a track longer than frames_force_dynamic_check_range whose previous that many
//   entries hold frames_force_dynamic dynamic ones is dynamic (and so latches: this entry counts
//   for the next ticks);
// - else the vote: each point of this tick's cluster against its nearest point (within 2 m) of
//   the cluster frame_skip entries back gives a velocity (z zeroed) over frame_skip * time_step;
//   points moving against the box's own velocity are left out, the rest vote when faster than
//   dynamic_velocity_threshold; a candidate has dynamic_voting_threshold of the votes and a
//   filter speed of at least the threshold, and is dynamic when the last
//   dynamic_consistency_threshold entries were all candidates (or people, or dynamic);
// - the output keeps boxes within 0.8 / 0.8 / 1.0 m of a target size.
// The original's nearest-point vector is uninitialised when no old point lies within 2 m; there
// the previous point's vector is used (zero for a cluster's first point), what the compiled
// original does when the storage is reused from the previous iteration.
// The nearest point is found through a grid (exactly: the grid answers only when the nearest lies
// closer than a cell, else every old point is scanned as the original does).
#include "detector/lvdot/classifier.hpp"

#include <cmath>
#include <cstdint>
#include <iterator>
#include <unordered_map>

#include "detector/lvdot/grid.hpp"

namespace storm::detector::lvdot {

namespace {
constexpr double kCell = 0.25;  // m, the nearest-point grid
}  // namespace

class NearestIndex {
 public:
  explicit NearestIndex(const Points& pts) : pts_(pts), index_(pts, kCell) {}
  // The original's scan: the first point with the smallest distance below 2 m; -1 for none.
  [[nodiscard]] int find(const Eigen::Vector3d& p) const {
    double best = index_.cell();
    int at = -1;
    index_.for_near(p, [&](int k) {
      const double d = (p - pts_[static_cast<size_t>(k)]).norm();
      if (d < best || (d == best && at >= 0 && k < at)) {
        best = d;
        at = k;
      }
    });
    if (at >= 0) return at;  // nearer than a cell: no point outside the 27 cells is as near
    double min_dist = 2;
    for (size_t k = 0; k < pts_.size(); ++k) {
      const double d = (p - pts_[k]).norm();
      if (std::abs(d) < min_dist) {
        min_dist = d;
        at = static_cast<int>(k);
      }
    }
    return at;
  }

 private:
  const Points& pts_;
  CellIndex<Eigen::Vector3d> index_;
};

Classifier::Classifier() = default;
Classifier::~Classifier() = default;
Classifier::Classifier(Classifier&&) noexcept = default;
Classifier& Classifier::operator=(Classifier&&) noexcept = default;

std::vector<DynamicBox> Classifier::classify(std::vector<Track>& tracks, const Config& config) {
  const double dt = config.time_step;
  ++tick_;
  std::vector<DynamicBox> dyn;
  for (Track& t : tracks) {
    Box& now = t.boxes[0];
    if (now.is_human) {
      dyn.push_back({now, t.id});
      continue;
    }
    const int gap = static_cast<int>(t.clouds.size()) < config.frame_skip + 1 ? static_cast<int>(t.clouds.size()) - 1
                                                                              : config.frame_skip;
    int dyna_frames = 0;
    const int range = config.frames_force_dynamic_check_range;
    if (static_cast<int>(t.boxes.size()) > range)
      for (int j = 1; j < range + 1; ++j) dyna_frames += t.boxes[static_cast<size_t>(j)].is_dynamic ? 1 : 0;
    if (dyna_frames >= config.frames_force_dynamic) {
      now.is_dynamic = true;
      dyn.push_back({now, t.id});
      continue;
    }
    const Points& cur = *t.clouds[0];
    const SharedPoints& prev_cloud = t.clouds[static_cast<size_t>(gap)];
    const Points& prev = *prev_cloud;
    const Box& then = t.boxes[static_cast<size_t>(gap)];
    Eigen::Vector3d v_box;
    v_box(0) = (now.x - then.x) / (dt * gap);
    v_box(1) = (now.y - then.y) / (dt * gap);
    v_box(2) = (now.z - then.z) / (dt * gap);
    const Eigen::Vector3d v_kf(now.Vx, now.Vy, 0.);
    int points = static_cast<int>(cur.size());
    int votes = 0;
    Cached& cached = cache_[prev_cloud.get()];
    if (!cached.index) {
      cached.cloud = prev_cloud;
      cached.index = std::make_unique<NearestIndex>(prev);
    }
    cached.used = tick_;
    const NearestIndex& nearest = *cached.index;
    Eigen::Vector3d nearest_vect = Eigen::Vector3d::Zero();
    for (const auto& p : cur) {
      const int k = nearest.find(p);
      if (k >= 0) nearest_vect = p - prev[static_cast<size_t>(k)];
      Eigen::Vector3d v = nearest_vect / (dt * gap);
      v(2) = 0;
      const double sim = v.dot(v_box) / (v.norm() * v_box.norm());
      if (sim < 0)
        --points;
      else if (v.norm() > config.dynamic_velocity_threshold)
        ++votes;
    }
    const double ratio = points > 0 ? static_cast<double>(votes) / static_cast<double>(points) : 0;
    if (ratio >= config.dynamic_voting_threshold && v_kf.norm() >= config.dynamic_velocity_threshold) {
      now.is_dynamic_candidate = true;
      int consistent = 0;
      const int need = config.dynamic_consistency_threshold;
      if (static_cast<int>(t.boxes.size()) >= need)
        for (int j = 0; j < need; ++j) {
          const Box& e = t.boxes[static_cast<size_t>(j)];
          consistent += (e.is_dynamic_candidate || e.is_human || e.is_dynamic) ? 1 : 0;
        }
      if (consistent == need) {
        now.is_dynamic = true;
        dyn.push_back({now, t.id});
      }
    }
  }
  for (auto it = cache_.begin(); it != cache_.end();)  // indexes no vote used in this tick or the last
    it = it->second.used + 1 < tick_ ? cache_.erase(it) : std::next(it);
  if (!config.target_constrain_size) return dyn;
  std::vector<DynamicBox> kept;
  const auto& s = config.target_object_size;
  for (const auto& d : dyn)
    if (std::abs(d.box.x_width - s[0]) < 0.8 && std::abs(d.box.y_width - s[1]) < 0.8 &&
        std::abs(d.box.z_width - s[2]) < 1.0)
      kept.push_back(d);
  return kept;
}

}  // namespace storm::detector::lvdot
