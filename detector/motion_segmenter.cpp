#include "detector/motion_segmenter.hpp"

#include "detector/voxel_walk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

namespace storm::detector {

void MosConfig::validate() const {
  grid.validate();
  if (!(tau_u > 0 && tau_u <= 60))
    throw std::invalid_argument(fmt::format("mos.tau_u = {}: allowed (0, 60] s", tau_u));
  if (!(tau_o > 0 && tau_o <= 60))
    throw std::invalid_argument(fmt::format("mos.tau_o = {}: allowed (0, 60] s", tau_o));
  if (!(free_margin >= 0 && free_margin <= 2))
    throw std::invalid_argument(fmt::format("mos.free_margin = {}: allowed 0 .. 2 m", free_margin));
  if (!(edge_margin >= 0 && edge_margin <= 20))
    throw std::invalid_argument(fmt::format("mos.edge_margin = {}: allowed 0 .. 20 m", edge_margin));
  if (!(fov_min_deg < fov_max_deg))
    throw std::invalid_argument(
        fmt::format("mos.fov_min = {}, fov_max = {}: need fov_min < fov_max (degrees)", fov_min_deg, fov_max_deg));
  if (!(pose_jump >= 0 && pose_jump <= 100))
    throw std::invalid_argument(fmt::format("mos.pose_jump = {}: allowed 0 .. 100 m (0: never)", pose_jump));
  if (!(pose_jump_yaw >= 0 && pose_jump_yaw <= 180))
    throw std::invalid_argument(fmt::format("mos.pose_jump_yaw = {}: allowed 0 .. 180 deg (0: never)", pose_jump_yaw));
  if (!(min_range >= 0 && max_range > min_range))
    throw std::invalid_argument(
        fmt::format("mos.min_range = {}, max_range = {}: need 0 <= min < max", min_range, max_range));
}

namespace {
// Calls visit(flat index) for voxel idx and each of its 26 neighbours inside the grid, in order,
// until visit returns false; returns whether none did.
template <typename Visit>
bool each_neighbour(const OccupancyGrid& g, size_t idx, Visit&& visit) {
  const auto nx = static_cast<size_t>(g.dims().x()), ny = static_cast<size_t>(g.dims().y());
  const Eigen::Vector3i c(static_cast<int>(idx % nx), static_cast<int>(idx / nx % ny),
                          static_cast<int>(idx / (nx * ny)));
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
        if (g.inside(q) && !visit(g.flat(q))) return false;
      }
  return true;
}
}  // namespace

MotionSegmenter::MotionSegmenter(const MosConfig& config) : config_(config) { config_.validate(); }

void MotionSegmenter::traverse_free(const Eigen::Vector3d& from, const Eigen::Vector3d& to, uint32_t mark) {
  walk_voxels(*grid_, from, to, [&](size_t u) {
    if (marks_[u].free != mark) {
      marks_[u].free = mark;
      touch(u, mark);
    }
  });
}

// This scan's occupied voxels, and the neighbours they keep from becoming free.
void MotionSegmenter::mark_occupied(const MosResult& out, uint32_t mark) {
  OccupancyGrid& g = *grid_;
  const size_t n = out.used.size();
  const Eigen::Vector3i dims = g.dims();
  for (size_t i = 0; i < n; ++i) {
    if (!out.used[i]) continue;
    const Eigen::Vector3i& c = cell_[i];
    const size_t ci = g.flat(c);
    if (marks_[ci].occ == mark) continue;  // neighbours already blocked by an earlier point
    marks_[ci].occ = mark;
    touch(ci, mark);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
          if ((q.array() < 0).any() || (q.array() >= dims.array()).any()) continue;
          const size_t qi = g.flat(q);
          marks_[qi].block = mark;
          touch(qi, mark);
        }
  }
}

// Free space: from the sensor to free_margin before each point (a wider margin near the field of
// view's edges, edge_guard); one ray per end voxel (the rays into one 0.2 m voxel cross nearly the
// same voxels: casting each cost 2-3x the time).
void MotionSegmenter::cast_free(const Frame& frame, const MosResult& out, uint32_t mark) {
  OccupancyGrid& g = *grid_;
  const size_t n = out.used.size();
  const std::vector<Eigen::Vector3d>& origin = origin_;
  const auto sine_deg = [](double deg) { return std::sin(std::clamp(deg, -90.0, 90.0) * (M_PI / 180.0)); };
  const double sin_edge_lo = sine_deg(config_.fov_min_deg + config_.edge_guard_deg);
  const double sin_edge_hi = sine_deg(config_.fov_max_deg - config_.edge_guard_deg);
  for (size_t i = 0; i < n; ++i) {
    if (!out.used[i]) continue;
    const size_t end = g.flat(cell_[i]);
    if (marks_[end].ray == mark) continue;
    marks_[end].ray = mark;
    const Eigen::Vector3d d = out.world[i] - origin[i];
    const double len = d.norm();
    double margin = config_.free_margin;
    if (config_.edge_guard_deg > 0) {  // elevation < lo or > hi, as z / r against their sines
      const FramePoint& p = frame.points[i];
      const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
      if (p.z < r * sin_edge_lo || p.z > r * sin_edge_hi) margin = std::max(margin, config_.edge_margin);
    }
    if (len <= margin) continue;
    traverse_free(origin[i], origin[i] + d * ((len - margin) / len), mark);
  }
}

// The update of a = {o, t_o, t_u, f} for every voxel this scan observed, then Dynablox's spread:
// a voxel that stopped being free space takes its neighbours along.
void MotionSegmenter::update_voxels(float now, uint32_t mark) {
  OccupancyGrid& g = *grid_;
  for (const size_t idx : touched_)
    if (marks_[idx].occ == mark || marks_[idx].free == mark) observed_[idx] = 1;
  // Whether every neighbour of voxel idx has been observed (voxels outside the grid count as observed).
  const auto neighbours_observed = [&](size_t idx) {
    return each_neighbour(g, idx, [&](size_t q) { return observed_[q] != 0; });
  };
  for (const size_t idx : touched_) {
    Voxel& v = g.at(idx);
    const Marks& m = marks_[idx];
    if (m.occ == mark) {
      if (!v.occupied || v.occupied_since < 0) v.occupied_since = now;
      v.occupied = 1;
      v.free_since = -1.f;
      if (now - v.occupied_since >= config_.tau_o && v.free) {
        v.free = 0;
        if (config_.static_spreads) unfree_.push_back(idx);
      }
    } else if (m.block == mark) {
      // A neighbour is occupied: not free space (yet). Nor is it seen empty, so an occupied
      // streak goes on (a surface that returns a point in every other scan stays occupied).
      v.free_since = -1.f;
      if (!config_.blocked_keeps_occupied) v.occupied = 0;
    } else if (m.free == mark) {
      if (v.occupied || v.free_since < 0) v.free_since = now;
      v.occupied = 0;
      v.occupied_since = -1.f;
      if (!v.free && now - v.free_since >= config_.tau_u &&
          (!config_.observed_neighbours || neighbours_observed(idx)))
        v.free = 1;
    }
  }
  for (const size_t idx : unfree_)
    each_neighbour(g, idx, [&](size_t q) {
      g.at(q).free = 0;
      return true;
    });
  unfree_.clear();
}

const MosResult& MotionSegmenter::process(const Frame& frame) {
  const size_t n = frame.points.size();
  MosResult& out = result_;
  out.dynamic.assign(n, 0);
  out.used.assign(n, 0);
  out.world.resize(n);
  if (std::string why = frame_problem(frame, last_stamp_); !why.empty()) {
    ++warnings_.rejected_frames;
    warnings_.last = std::move(why);
    last_rejected_ = true;
    return out;  // nothing used, the grid as it was
  }
  const bool after_rejection = last_rejected_;
  last_rejected_ = false;
  last_stamp_ = frame.stamp;
  if (grid_ && pose_jumped(frame, after_rejection)) {
    ++warnings_.pose_jumps;
    warnings_.last = fmt::format("the pose jumped at {:.3f} s: the grid {}", frame.stamp,
                                 config_.pose_jump_reanchor && prediction_trusted_ ? "moved with it" : "started afresh");
    // The jump is measured against a constant-velocity prediction; after a gap in the stamps or
    // a rejected scan (a clock that stepped, lost or late scans) that prediction is not to be
    // trusted, and moving the grid by it could misplace it: started afresh then.
    if (config_.pose_jump_reanchor && prediction_trusted_) reanchor(jump_, frame.T_world_sensor.translation());
    else grid_.reset();
  }
  if (!grid_) {
    // The voxels keep times as float seconds since epoch_, a multiple of 1024 s at or before the
    // first stamp: a robot's clock (1.7e9 s) would leave a float 128 s apart, and a simulation's
    // stamps (under 1024 s) keep epoch 0, their own values.
    epoch_ = 1024.0 * std::floor(frame.stamp / 1024.0);
    grid_.emplace(config_.grid, frame.T_world_sensor.translation());
    const size_t cells = static_cast<size_t>(grid_->dims().prod());
    marks_.assign(cells, Marks{});
    observed_.assign(cells, 0);
  }
  OccupancyGrid& g = *grid_;
  const uint32_t mark = ++scan_;
  touched_.clear();
  std::vector<Eigen::Vector3d>& origin = origin_;
  origin.resize(n);
  cell_.resize(n);
  deskew(frame, out.world, &origin);
  for (size_t i = 0; i < n; ++i) {
    const FramePoint& p = frame.points[i];
    const double r = Eigen::Vector3d(p.x, p.y, p.z).norm();
    if (!std::isfinite(r) || !std::isfinite(p.t)) {
      ++warnings_.dropped_points;
      continue;
    }
    if (r < config_.min_range || r > config_.max_range) continue;
    const Eigen::Vector3i c = g.cell(out.world[i]);
    if (!g.inside(c)) continue;
    out.used[i] = 1;
    cell_[i] = c;
    // Dynamic: occupied now, in a voxel that was free space until this scan.
    out.dynamic[i] = g.at(g.flat(c)).free;
  }
  mark_occupied(out, mark);
  cast_free(frame, out, mark);
  update_voxels(static_cast<float>(frame.stamp - epoch_), mark);
  return out;
}

bool MotionSegmenter::pose_jumped(const Frame& frame, bool after_rejection) {
  const Pose& T = frame.T_world_sensor;
  bool jumped = false;
  if (recent_.size() == 2) {
    // Constant velocity from the last two poses, to this stamp.
    const double dt0 = recent_t_[1] - recent_t_[0], dt = frame.stamp - recent_t_[1];
    const double s = dt0 > 0 ? dt / dt0 : 0;
    prediction_trusted_ = !after_rejection && s <= 2.5;
    const Eigen::Vector3d predicted = recent_[1].translation() + s * (recent_[1].translation() - recent_[0].translation());
    const auto yaw = [](const Pose& P) { return std::atan2(P.linear()(1, 0), P.linear()(0, 0)); };
    const auto wrap = [](double a) { return std::remainder(a, 2 * 3.14159265358979323846); };
    const double yaw_predicted = yaw(recent_[1]) + s * wrap(yaw(recent_[1]) - yaw(recent_[0]));
    const double dyaw = std::abs(wrap(yaw(T) - yaw_predicted)) * 180 / 3.14159265358979323846;
    Pose P = Pose::Identity();  // the predicted pose: turned on at the recent yaw rate, moved at the recent velocity
    P.linear() = Eigen::AngleAxisd(yaw_predicted - yaw(recent_[1]), Eigen::Vector3d::UnitZ()) * recent_[1].linear();
    P.translation() = predicted;
    jump_ = T * P.inverse();
    const double dp = (T.translation() - predicted).norm();
    // A jump stands out of the odometry's own scatter: beyond the bound and 4 x the recent RMS of
    // these prediction errors (a noisy estimate is noise, not a jump to start afresh for).
    jumped = (config_.pose_jump > 0 && dp > config_.pose_jump && dp > 4 * std::sqrt(err2_)) ||
             (config_.pose_jump_yaw > 0 && dyaw > config_.pose_jump_yaw && dyaw > 4 * std::sqrt(yaw_err2_));
    if (!jumped) err2_ = 0.9 * err2_ + 0.1 * dp * dp, yaw_err2_ = 0.9 * yaw_err2_ + 0.1 * dyaw * dyaw;
  }
  if (jumped) recent_.clear(), recent_t_.clear();
  recent_.push_back(T), recent_t_.push_back(frame.stamp);
  if (recent_.size() > 2) recent_.erase(recent_.begin()), recent_t_.erase(recent_t_.begin());
  return jumped;
}

void MotionSegmenter::reanchor(const Pose& by, const Eigen::Vector3d& centre) {
  const OccupancyGrid old = std::move(*grid_);
  const std::vector<uint8_t> seen = std::move(observed_);
  grid_.emplace(config_.grid, centre);
  OccupancyGrid& g = *grid_;
  const size_t cells = static_cast<size_t>(g.dims().prod());
  observed_.assign(cells, 0);
  const Pose back = by.inverse();
  const double res = g.resolution();
  for (int z = 0; z < g.dims().z(); ++z)
    for (int y = 0; y < g.dims().y(); ++y)
      for (int x = 0; x < g.dims().x(); ++x) {
        const Eigen::Vector3d c = g.origin() + res * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
        const auto from = old.index(back * c);
        if (!from) continue;
        const size_t i = g.flat({x, y, z});
        g.at(i) = old.at(*from);
        observed_[i] = seen[*from];
      }
  // This scan's marks start clean (the scan counter goes on, so no stale mark matches).
  marks_.assign(cells, Marks{});
}

void split_points(const MosResult& r, const OccupancyGrid& g, bool grow,
                  std::vector<Eigen::Vector3d>& dynamic, std::vector<Eigen::Vector3d>& statics) {
  dynamic.clear();
  statics.clear();
  std::unordered_set<size_t> grown;
  if (grow)
    for (size_t i = 0; i < r.world.size(); ++i) {
      if (!r.used[i] || !r.dynamic[i]) continue;
      const Eigen::Vector3i c = g.cell(r.world[i]);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
            if (g.inside(q)) grown.insert(g.flat(q));
          }
    }
  for (size_t i = 0; i < r.world.size(); ++i) {
    if (!r.used[i]) continue;
    const bool in = r.dynamic[i] || (grow && grown.count(g.flat(g.cell(r.world[i]))));
    (in ? dynamic : statics).push_back(r.world[i]);
  }
}

}  // namespace storm::detector
