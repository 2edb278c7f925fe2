#include "harness/frame_score.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

namespace storm::harness {

void MarkerHistory::add(double stamp, const std::vector<TruthObject>& present) {
  std::vector<Eigen::Vector3d> markers;
  for (const auto& t : present) markers.push_back(t.reference);
  past_.emplace_back(stamp, std::move(markers));
  while (!past_.empty() && past_.front().first < stamp - kTrailWindow) past_.pop_front();
}

bool MarkerHistory::near_past(const Eigen::Vector3d& p, double stamp, double r) const {
  for (const auto& [t, markers] : past_) {
    if (t >= stamp || t < stamp - kTrailWindow) continue;
    for (const auto& m : markers)
      if ((m - p).head<2>().norm() <= r) return true;
  }
  return false;
}

std::vector<DetectorResult::Episode> worst_episodes(const std::vector<FrameRow>& rows, size_t n) {
  using Episode = DetectorResult::Episode;
  std::map<std::tuple<std::string, std::string, int64_t>, Episode> open;
  std::vector<Episode> done;
  for (const auto& r : rows) {
    if (r.cause.empty()) continue;
    const bool miss = r.truth_id >= 0;
    const auto key = std::make_tuple(std::string(miss ? "miss" : "false_positive"), r.cause, miss ? r.truth_id : r.det_id);
    auto it = open.find(key);
    if (it != open.end() && r.frame > it->second.last + 3) {
      done.push_back(it->second);
      open.erase(it);
      it = open.end();
    }
    if (it == open.end()) {
      open[key] = Episode{std::get<0>(key), r.cause, std::get<2>(key), r.frame, r.frame, 1};
    } else {
      it->second.last = r.frame;
      ++it->second.frames;
    }
  }
  for (auto& [k, e] : open) done.push_back(e);
  std::sort(done.begin(), done.end(), [](const Episode& a, const Episode& b) {
    return a.frames != b.frames ? a.frames > b.frames : a.first < b.first;
  });
  if (done.size() > n) done.resize(n);
  return done;
}

const std::vector<std::string>& miss_causes() {
  static const std::vector<std::string> c = {"not_warm",      "occluded",  "few_returns", "merged_mover",
                                             "merged_static", "displaced", "other"};
  return c;
}
const std::vector<std::string>& false_positive_causes() {
  static const std::vector<std::string> c = {"split", "trail", "static", "other"};
  return c;
}

namespace {

using Vec2 = Eigen::Vector2d;

bool box_holds_xy(const detector::Track& d, const Eigen::Vector3d& p) {
  return p.x() >= d.box_min.x() && p.x() <= d.box_max.x() && p.y() >= d.box_min.y() && p.y() <= d.box_max.y();
}

// Whether a detection's box reaches into a static obstacle: some of the box's floor rectangle lies
// inside the footprint (sampled on a 5 cm lattice) and its bottom is below the obstacle's top.
bool box_meets_static(const detector::Track& d, const std::vector<ObstacleFootprint>& obstacles) {
  const Vec2 lo = d.box_min.head<2>(), hi = d.box_max.head<2>();
  for (const auto& o : obstacles) {
    if (d.box_min.z() > o.height) continue;
    if (sim::distance(o.footprint, (lo + hi) / 2) > (hi - lo).norm() / 2) continue;
    const int nx = std::max(1, static_cast<int>((hi.x() - lo.x()) / 0.05)),
              ny = std::max(1, static_cast<int>((hi.y() - lo.y()) / 0.05));
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j)
        if (o.footprint.contains(lo + Vec2((hi.x() - lo.x()) * i / nx, (hi.y() - lo.y()) * j / ny))) return true;
  }
  return false;
}

double nearest_static(const Eigen::Vector3d& p, const std::vector<ObstacleFootprint>& obstacles) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles) best = std::min(best, sim::distance(o.footprint, p.head<2>()));
  return best;
}

std::string miss_cause(const FrameTruth& f, size_t ti, const std::vector<detector::Track>& tracks,
                       const std::vector<Match>& matches) {
  const TruthObject& t = f.present[f.truth[ti]];
  if (f.since_start < kWarmUp) return "not_warm";
  if (t.returns == 0) return "occluded";
  if (t.returns < kFewReturns) return "few_returns";
  // The nearest detection in the ground plane.
  size_t near = tracks.size();
  double near_d = kBelongRadius;
  for (size_t j = 0; j < tracks.size(); ++j) {
    const double d = (tracks[j].position - t.reference).head<2>().norm();
    if (d <= near_d) near_d = d, near = j;
  }
  const auto& obstacles = f.obstacles ? *f.obstacles : std::vector<ObstacleFootprint>{};
  if (near < tracks.size()) {
    for (const auto& m : matches)
      if (m.detection == near && m.truth != ti && m.distance <= kCauseDist) return "merged_mover";
    for (size_t a = 0; a < f.present.size(); ++a)
      if (a != f.truth[ti] && box_holds_xy(tracks[near], f.present[a].reference)) return "merged_mover";
    if (box_meets_static(tracks[near], obstacles)) return "merged_static";
    return "displaced";
  }
  if (nearest_static(t.reference, obstacles) <= kNearStatic || t.proximity <= kNearStatic) return "merged_static";
  return "other";
}

std::string false_positive_cause(const FrameTruth& f, const detector::Track& d) {
  for (const auto& a : f.present)
    if ((a.reference - d.position).head<2>().norm() <= kSplitRadius) return "split";
  if (f.history && f.history->near_past(d.position, f.stamp, kBelongRadius)) return "trail";
  if (f.obstacles && nearest_static(d.position, *f.obstacles) <= kNearStatic) return "static";
  return "other";
}

// Which actor each detection belongs to: a truth's (a hit), else one outside truth (ignored,
// neither true nor false, unless the strict matching paired it), else none (false).
struct Ownership {
  std::vector<int> belongs;  // index into f.present, -1: none
  std::vector<bool> ignored;
  size_t hits = 0, ignored_count = 0;
};

Ownership ownership(const FrameTruth& f, const std::vector<detector::Track>& tracks, const std::vector<Match>& strict) {
  std::vector<ActorExtent> in_truth, outside;
  std::vector<size_t> in_idx, out_idx;
  std::vector<bool> is_truth(f.present.size(), false);
  for (const size_t i : f.truth) is_truth[i] = true;
  for (size_t i = 0; i < f.present.size(); ++i) {
    const auto& a = f.present[i];
    (is_truth[i] ? in_truth : outside).push_back({a.reference, a.box_min, a.box_max});
    (is_truth[i] ? in_idx : out_idx).push_back(i);
  }
  std::vector<bool> strict_paired(tracks.size(), false);
  for (const auto& m : strict) strict_paired[m.detection] = true;
  Ownership o;
  o.belongs.assign(tracks.size(), -1);
  o.ignored.assign(tracks.size(), false);
  for (size_t j = 0; j < tracks.size(); ++j) {
    if (const int b = belongs_to(tracks[j].position, in_truth); b >= 0) {
      o.belongs[j] = static_cast<int>(in_idx[static_cast<size_t>(b)]);
      ++o.hits;
    } else if (const int c = belongs_to(tracks[j].position, outside); c >= 0 && !strict_paired[j]) {
      o.belongs[j] = static_cast<int>(out_idx[static_cast<size_t>(c)]);
      o.ignored[j] = true;
      ++o.ignored_count;
    }
  }
  return o;
}

// Both scorings' counts at every curve threshold.
void add_curves(DetectorResult& r, const FrameTruth& f, size_t detections, const std::vector<Match>& strict,
                const std::vector<Match>& paper, const Ownership& own) {
  const size_t hits = own.hits, n_ignored = own.ignored_count;
  for (int c = 0; c < kCurvePoints; ++c) {
    const double th = curve_threshold(c);
    Counts& s = r.strict_curve[static_cast<size_t>(c)];
    Counts& p = r.curve[static_cast<size_t>(c)];
    size_t tp = 0;
    for (const auto& m : strict)
      if (m.distance <= th) ++tp, s.err_sum += m.distance;
    s.tp += tp;
    s.hits += tp;
    s.fn += f.truth.size() - tp;
    s.fp += detections - tp - n_ignored;
    s.ignored += n_ignored;
    tp = 0;
    for (const auto& m : paper)
      if (m.distance <= th) ++tp, p.err_sum += m.distance;
    p.tp += tp;
    p.fn += f.truth.size() - tp;
    p.hits += hits;
    p.fp += detections - hits - n_ignored;
    p.ignored += n_ignored;
  }
}

// A row per truth (matched or missed, with the miss's cause), its visibility and breakdown bins.
void add_truth_rows(DetectorResult& r, BinMap& bins, const FrameTruth& f, const std::vector<detector::Track>& tracks,
                    const std::vector<Match>& strict, const std::vector<Match>& paper) {
  std::vector<const Match*> paper_of(f.truth.size(), nullptr), strict_of(f.truth.size(), nullptr);
  for (const auto& m : paper) paper_of[m.truth] = &m;
  for (const auto& m : strict) strict_of[m.truth] = &m;
  for (size_t i = 0; i < f.truth.size(); ++i) {
    const TruthObject& t = f.present[f.truth[i]];
    const double speed = t.velocity.norm();
    FrameRow row;
    row.frame = f.frame;
    row.stamp = f.stamp;
    row.truth_id = t.id;
    row.kind = t.kind;
    row.visibility = t.returns;
    row.proximity = t.proximity;
    row.speed = speed;
    row.truth_pos = t.reference;
    const Match* m = paper_of[i];
    if (m) {
      row.det_id = tracks[m->detection].id;
      row.distance = m->distance;
      row.det_pos = tracks[m->detection].position;
    }
    if (strict_of[i]) {
      row.strict_det_id = tracks[strict_of[i]->detection].id;
      row.strict_distance = strict_of[i]->distance;
    }
    if (!m || m->distance > kCauseDist) {
      row.cause = miss_cause(f, i, tracks, paper);
      ++r.fn_causes[row.cause];
    }
    r.rows.push_back(row);
    const double found = m ? m->distance : -1.0;
    if (t.returns > 0) {
      ++r.visible.truth;
      for (size_t j = 0; j < 3; ++j) r.visible.found[j] += found >= 0 && found <= kTableDist[j];
    }
    const std::pair<std::string, std::string> keys[5] = {{"kind", t.kind},
                                                         {"speed", speed_bin(speed)},
                                                         {"visibility", visibility_bin(t.returns)},
                                                         {"proximity", proximity_bin(t.proximity)},
                                                         {"sensor_speed", sensor_speed_bin(f.sensor_speed)}};
    for (const auto& [attr, bin] : keys) {
      BinCounts& b = bins[attr][bin];
      ++b.truth;
      for (size_t j = 0; j < 3; ++j) b.found[j] += found >= 0 && found <= kTableDist[j];
    }
    if (t.in_camera_view >= 0) {  // jobs with a camera: in its view or outside
      BinCounts& b = bins["camera"][t.in_camera_view ? "in view" : "outside"];
      ++b.truth;
      for (size_t j = 0; j < 3; ++j) b.found[j] += found >= 0 && found <= kTableDist[j];
    }
  }
}

// A row per detection the paper's matching left unmatched, with a false positive's cause.
void add_detection_rows(DetectorResult& r, const FrameTruth& f, const std::vector<detector::Track>& tracks,
                        const std::vector<Match>& paper, const Ownership& own) {
  std::vector<bool> det_matched(tracks.size(), false);
  for (const auto& m : paper) det_matched[m.detection] = true;
  for (size_t j = 0; j < tracks.size(); ++j) {
    if (det_matched[j]) continue;
    FrameRow row;
    row.frame = f.frame;
    row.stamp = f.stamp;
    row.det_id = tracks[j].id;
    row.det_pos = tracks[j].position;
    row.belongs = own.belongs[j] >= 0 ? static_cast<int64_t>(f.present[static_cast<size_t>(own.belongs[j])].id) : -1;
    row.ignored = own.ignored[j];
    if (own.belongs[j] < 0) {
      row.cause = false_positive_cause(f, tracks[j]);
      ++r.fp_causes[row.cause];
    }
    r.rows.push_back(row);
  }
}

}  // namespace

void score_frame(const FrameTruth& f, const std::vector<detector::Track>& tracks, DetectorResult& r, BinMap& bins) {
  const double max_dist = curve_threshold(kCurvePoints - 1);
  std::vector<Eigen::Vector3d> centers, markers, det_pos;
  for (const size_t i : f.truth) centers.push_back(f.present[i].center), markers.push_back(f.present[i].reference);
  for (const auto& t : tracks) det_pos.push_back(t.position);
  const auto strict = match_pairs(centers, det_pos, max_dist);
  const auto paper = match_pairs(markers, det_pos, max_dist, true);
  const Ownership own = ownership(f, tracks, strict);
  add_curves(r, f, tracks.size(), strict, paper, own);
  // This frame's own counts at 0.5 m (the paper's scoring), for windows of time (faults).
  FrameCount fc{f.frame, f.since_start, {}};
  for (const auto& m : paper)
    if (m.distance <= 0.5) ++fc.at50.tp;
  fc.at50.fn = f.truth.size() - fc.at50.tp;
  fc.at50.hits = own.hits;
  fc.at50.fp = tracks.size() - own.hits - own.ignored_count;
  r.frame_counts.push_back(fc);
  add_truth_rows(r, bins, f, tracks, strict, paper);
  add_detection_rows(r, f, tracks, paper, own);
}

}  // namespace storm::harness
