#include "ros/scan_frames.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "harness/errors.hpp"

namespace storm::rosio {

using detector::Pose;
using detector::Vec3;

bool PoseSeries::add(double t, const Pose& T, const Vec3& v_body) {
  if (!samples_.empty() && !(t > samples_.back().t)) return false;
  samples_.push_back({t, T, v_body});
  return true;
}

PoseSeries PoseSeries::constant(const Pose& T) {
  PoseSeries s;
  s.constant_ = true;
  s.fixed_ = T;
  return s;
}

void PoseSeries::derive_velocity() {
  const size_t n = samples_.size();
  for (size_t i = 0; i < n && n > 1; ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
    const Vec3 v_world = (samples_[b].T.translation() - samples_[a].T.translation()) / (samples_[b].t - samples_[a].t);
    samples_[i].v_body = samples_[i].T.linear().transpose() * v_world;
  }
}

bool PoseSeries::covers(double a, double b, double slack) const {
  if (constant_) return true;
  if (samples_.empty()) return false;
  return a >= samples_.front().t - slack && b <= samples_.back().t + slack;
}

size_t PoseSeries::segment(double t, double& w) const {
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double x, const Sample& s) { return x < s.t; });
  if (it == samples_.begin()) {
    w = 0;
    return 0;
  }
  if (it == samples_.end()) {
    w = 1;
    return samples_.size() - 2;
  }
  const size_t j = static_cast<size_t>(it - samples_.begin()) - 1;
  w = (t - samples_[j].t) / (samples_[j + 1].t - samples_[j].t);
  return j;
}

Pose PoseSeries::at(double t) const {
  if (constant_) return fixed_;
  if (samples_.size() == 1) return samples_.front().T;
  double w = 0;
  const size_t j = segment(t, w);
  const Pose &a = samples_[j].T, &b = samples_[j + 1].T;
  if (w <= 0 || a.matrix() == b.matrix()) return a;  // equal samples: exactly that pose (a sensor at rest)
  if (w >= 1) return b;
  Pose p = Pose::Identity();
  p.linear() = Eigen::Quaterniond(a.linear()).slerp(w, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  p.translation() = (1 - w) * a.translation() + w * b.translation();
  return p;
}

Vec3 PoseSeries::v_body_at(double t) const {
  if (constant_) return Vec3::Zero();
  if (samples_.size() == 1) return samples_.front().v_body;
  double w = 0;
  const size_t j = segment(t, w);
  w = std::clamp(w, 0.0, 1.0);
  return (1 - w) * samples_[j].v_body + w * samples_[j + 1].v_body;
}

bool TfTree::add(const std::string& parent, const std::string& child, double t, const Pose& T, bool is_static) {
  auto& e = by_child_[child];
  e.parent = parent;
  if (is_static) {
    e.is_static = true;
    e.series = PoseSeries::constant(T);
    return true;
  }
  if (e.is_static) return true;  // a static transform wins over a dynamic one of the same edge
  return e.series.add(t, T);
}

std::string TfTree::frames() const {
  std::string out;
  for (const auto& [child, e] : by_child_) out += (out.empty() ? "" : ", ") + e.parent + " -> " + child;
  return out.empty() ? "none" : out;
}

PoseSeries TfTree::chain(const std::string& world, const std::string& sensor) const {
  std::vector<const Edge*> edges;  // sensor's edge first
  std::set<std::string> seen;
  for (std::string at = sensor; at != world;) {
    const auto it = by_child_.find(at);
    if (it == by_child_.end() || !seen.insert(at).second)
      throw std::runtime_error(fmt::format("no chain of transforms from '{}' up to '{}' (the bag's /tf has: {})",
                                           sensor, world, frames()));
    edges.push_back(&it->second);
    at = it->second.parent;
  }
  std::set<double> times;
  for (const Edge* e : edges)
    if (!e->is_static)
      for (const auto& s : e->series.samples()) times.insert(s.t);
  const auto compose = [&](double t) {
    Pose T = Pose::Identity();
    for (auto it = edges.rbegin(); it != edges.rend(); ++it) T = T * (*it)->series.at(t);
    return T;
  };
  if (times.empty()) return PoseSeries::constant(compose(0));
  PoseSeries out;
  // Times where every dynamic edge has samples around them.
  double lo = -1e300, hi = 1e300;
  for (const Edge* e : edges)
    if (!e->is_static && e->series.size()) {
      lo = std::max(lo, e->series.first());
      hi = std::min(hi, e->series.last());
    }
  for (double t : times)
    if (t >= lo && t <= hi) out.add(t, compose(t));
  out.derive_velocity();
  return out;
}

void frame_times(const Cloud& c, double& t_start, double& stamp) {
  t_start = stamp = c.header_stamp;
  if (c.points.empty() || c.time_kind == TimeKind::none) return;
  double lo = c.points.front().time, hi = lo;
  for (const auto& p : c.points) {
    lo = std::min(lo, p.time);
    hi = std::max(hi, p.time);
  }
  if (lo < c.header_stamp - 1e-9) t_start = lo;
  stamp = std::max(hi, t_start);
}

detector::Frame make_frame(const Cloud& c, const PoseSeries* poses, const ScanTimes* times) {
  detector::Frame f;
  if (times) {
    f.t_start = times->t_start;
    f.stamp = std::max(times->stamp, times->t_start);
  } else {
    frame_times(c, f.t_start, f.stamp);
  }
  f.points.reserve(c.points.size());
  for (const auto& p : c.points)
    f.points.push_back({p.x, p.y, p.z, p.intensity, static_cast<float>(std::max(0.0, p.time - f.t_start))});
  // Points without a position (NaN or infinite: no return) go on as NaN, after the others, so that
  // each detector drops and counts them as it does for any recording (the run's warning line).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.points.insert(f.points.end(), c.nan_points, detector::FramePoint{nan, nan, nan, 0.f, 0.f});
  if (!poses) return f;
  f.T_world_sensor = poses->at(f.stamp);
  f.v_body = poses->v_body_at(f.stamp);
  const double span = f.stamp - f.t_start;
  const size_t n = span > 0 ? std::clamp<size_t>(static_cast<size_t>(std::ceil(span / 0.005)) + 1, 2, 101) : 1;
  f.sensor_poses.t0 = f.t_start;
  f.sensor_poses.dt = n > 1 ? span / static_cast<double>(n - 1) : 0;
  for (size_t i = 0; i < n; ++i) f.sensor_poses.poses.push_back(poses->at(f.t_start + f.sensor_poses.dt * static_cast<double>(i)));
  return f;
}

Coverage pose_coverage(const std::vector<std::pair<double, double>>& spans, const PoseSeries& poses,
                       const std::string& where, const std::string& topic, const std::string& pose_source) {
  Coverage c;
  c.keep.assign(spans.size(), true);
  std::optional<size_t> first;
  size_t last = 0;
  for (size_t i = 0; i < spans.size(); ++i) {
    if (poses.covers(spans[i].first, spans[i].second)) {
      ++c.kept;
      continue;
    }
    c.keep[i] = false;
    if (!first) first = i;
    last = i;
  }
  const size_t skipped = spans.size() - c.kept;
  if (spans.empty() || c.kept == 0)
    throw harness::InputError(fmt::format(
        "{}: topic {}: no scan lies within the poses: the scans span [{:.6f}, {:.6f}] s, {} covers [{:.6f}, {:.6f}] s "
        "(--static for a sensor at rest)",
        where, topic, spans.empty() ? 0.0 : spans.front().first, spans.empty() ? 0.0 : spans.back().second,
        pose_source, poses.first(), poses.last()));
  if (skipped)
    c.warning = fmt::format(
        "warning: {}: {} of {} scans on {} skipped, outside the span of {} ([{:.6f}, {:.6f}] s): the first ending at "
        "{:.6f} s, the last at {:.6f} s",
        where, skipped, spans.size(), topic, pose_source, poses.first(), poses.last(), spans[*first].second,
        spans[last].second);
  return c;
}

void check_pose_gaps(const PoseSeries& poses, double max_gap, const std::string& where, const std::string& pose_source) {
  const auto& s = poses.samples();
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i].t - s[i - 1].t > max_gap)
      throw harness::InputError(fmt::format("{}: {} has a gap of {:.3f} s, from {:.6f} to {:.6f} s (allowed --max-pose-gap "
                                            "{} s: a longer one would be bridged by interpolation)",
                                            where, pose_source, s[i].t - s[i - 1].t, s[i - 1].t, s[i].t, max_gap));
}

}  // namespace storm::rosio
