#include "scenarios/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "scenarios/loader.hpp"
#include "sim/types.hpp"

namespace storm::scenarios {

namespace {

using sim::Vec3;

sim::Pose at_floor(const Vec2& c, double yaw, double z = 0.0) {
  return sim::make_pose(Vec3(c.x(), c.y(), z), 0, 0, yaw);
}

// Adds a box given in the obstacle's own frame (origin on the floor, yaw 0) to mesh and solids.
void add_box(Obstacle& o, const Vec3& size, const Vec3& local_centre, double local_yaw = 0.0) {
  const sim::Pose T =
      at_floor(o.footprint.center, o.footprint.yaw) * sim::make_pose(local_centre, 0, 0, local_yaw);
  o.mesh.append(sim::make_box(size), T);
  o.solids.push_back({T.translation(), size / 2, o.footprint.yaw + local_yaw});
}

// Collapsible table: a thin top on four 15 mm legs, each pair of legs joined by a low crossbar.
Obstacle table(const FixedObstacle& s, sim::Rng& rng) {
  const double len = s.size ? (*s.size)[0] : 1.8 * rng.uniform(0.97, 1.03);
  const double wid = s.size ? (*s.size)[1] : 0.75 * rng.uniform(0.97, 1.03);
  const double h = s.height.value_or(0.74 + rng.uniform(-0.01, 0.01));
  const double inset = 0.08;
  Obstacle o;
  o.footprint = {Vec2(s.at[0], s.at[1]), Vec2(len / 2, wid / 2), s.yaw_deg * sim::kDegToRad};
  o.height = h;
  o.mesh.append(sim::make_table(Vec3(len, wid, 0.03), h, 0.015, inset),
                at_floor(o.footprint.center, o.footprint.yaw));
  const sim::Pose T = at_floor(o.footprint.center, o.footprint.yaw);
  o.solids.push_back({T * Vec3(0, 0, h - 0.015), Vec3(len / 2, wid / 2, 0.015), o.footprint.yaw});  // top
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1})  // legs, as their bounding boxes
      o.solids.push_back({T * Vec3(sx * (len / 2 - inset), sy * (wid / 2 - inset), (h - 0.03) / 2),
                          Vec3(0.015, 0.015, (h - 0.03) / 2), o.footprint.yaw});
    add_box(o, Vec3(0.02, wid - 2 * inset, 0.02), Vec3(sx * (len / 2 - inset), 0, 0.15));  // crossbar
  }
  return o;
}

// Pillar: 0.3 m foam blocks of about 0.6 x 0.6 m, stacked with the small offsets and turns that
// interlocking blocks have.
Obstacle pillar(const FixedObstacle& s, sim::Rng& rng) {
  const double h = s.height.value_or(rng.uniform(1.0, 2.0));
  const double side = 0.6 * rng.uniform(0.97, 1.03);
  const int blocks = std::max(1, static_cast<int>(std::ceil(h / 0.3 - 1e-9)));
  Obstacle o;
  o.footprint = {Vec2(s.at[0], s.at[1]), Vec2(side / 2 + 0.02, side / 2 + 0.02), s.yaw_deg * sim::kDegToRad};
  o.height = h;
  double z = 0;
  for (int b = 0; b < blocks; ++b) {
    const double bh = std::min(0.3, h - z);
    if (bh < 0.02) break;
    const Vec3 off(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), z + bh / 2);
    add_box(o, Vec3(side, side, bh - 0.002), off, rng.uniform(-2, 2) * sim::kDegToRad);
    z += bh;
  }
  return o;
}

// Standing foam panel: a 6 cm wall on two feet.
Obstacle panel(const FixedObstacle& s, sim::Rng& rng) {
  const double w = s.width.value_or(1.2 * rng.uniform(0.95, 1.05));
  const double h = s.height.value_or(rng.uniform(1.3, 1.8));
  Obstacle o;
  o.footprint = {Vec2(s.at[0], s.at[1]), Vec2(w / 2, 0.175), s.yaw_deg * sim::kDegToRad};
  o.height = h;
  add_box(o, Vec3(w, 0.06, h - 0.05), Vec3(0, 0, 0.05 + (h - 0.05) / 2));
  for (int sx : {-1, 1}) add_box(o, Vec3(0.08, 0.35, 0.05), Vec3(sx * (w / 2 - 0.1), 0, 0.025));
  return o;
}

Obstacle box(const FixedObstacle& s, sim::Rng& rng) {
  const std::array<double, 3> size = s.size.value_or(
      std::array<double, 3>{rng.uniform(0.4, 0.8), rng.uniform(0.4, 0.8), rng.uniform(0.4, 1.0)});
  Obstacle o;
  o.footprint = {Vec2(s.at[0], s.at[1]), Vec2(size[0] / 2, size[1] / 2), s.yaw_deg * sim::kDegToRad};
  o.height = size[2];
  add_box(o, Vec3(size[0], size[1], size[2]), Vec3(0, 0, size[2] / 2));
  return o;
}

constexpr uint64_t kLayoutStream = 1ULL << 50;  // RNG streams of the layout (scans use 0, 1, ...)
constexpr int kTries = 4000;                    // placements tried per random obstacle

// The floor on a 10 cm grid with each cell's distance to the nearest obstacle or wall, to keep
// the floor walkable as obstacles are added: the cells where a person fits (kWalkClearance) must
// stay one connected region holding kConnected of them, so that nobody is boxed in.
constexpr double kWalkClearance = 0.38;  // m, half the width of a broad person plus a margin
constexpr double kConnected = 0.85;
class WalkGrid {
 public:
  WalkGrid(double rx, double ry)
      : rx_(rx), ry_(ry), nx_(int(std::ceil(rx / kRes))), ny_(int(std::ceil(ry / kRes))) {
    clear_.resize(static_cast<size_t>(nx_ * ny_));
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix) {
        const Vec2 c = centre(ix, iy);
        clear_[static_cast<size_t>(iy * nx_ + ix)] =
            std::min(rx_ / 2 - std::abs(c.x()), ry_ / 2 - std::abs(c.y()));
      }
  }
  void add(const Rect& r) { clear_ = with(r); }
  /// Would the walkable floor stay connected with this obstacle added?
  [[nodiscard]] bool stays_connected(const Rect& r) const {
    const std::vector<double> c = with(r);
    std::vector<int> seen(c.size(), 0);
    size_t walkable = 0, largest = 0;
    std::vector<int> stack;
    for (size_t i = 0; i < c.size(); ++i) walkable += c[i] >= kWalkClearance;
    for (size_t i0 = 0; i0 < c.size(); ++i0) {
      if (c[i0] < kWalkClearance || seen[i0]) continue;
      size_t n = 0;
      stack.push_back(static_cast<int>(i0));
      seen[i0] = 1;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        ++n;
        const int x = i % nx_, y = i / nx_;
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          if (x + dx < 0 || y + dy < 0 || x + dx >= nx_ || y + dy >= ny_) continue;
          const auto j = static_cast<size_t>((y + dy) * nx_ + x + dx);
          if (c[j] >= kWalkClearance && !seen[j]) seen[j] = 1, stack.push_back(static_cast<int>(j));
        }
      }
      largest = std::max(largest, n);
    }
    return walkable > 0 && static_cast<double>(largest) >= kConnected * static_cast<double>(walkable);
  }

 private:
  static constexpr double kRes = 0.1;
  [[nodiscard]] Vec2 centre(int ix, int iy) const {
    return {-rx_ / 2 + (ix + 0.5) * kRes, -ry_ / 2 + (iy + 0.5) * kRes};
  }
  // Clearances with r added; only cells within kWalkClearance of r can change their verdict.
  [[nodiscard]] std::vector<double> with(const Rect& r) const {
    std::vector<double> c = clear_;
    const double reach = r.half.norm() + kWalkClearance + kRes;
    const int x0 = std::max(0, int(std::floor((r.center.x() - reach + rx_ / 2) / kRes)));
    const int x1 = std::min(nx_ - 1, int(std::ceil((r.center.x() + reach + rx_ / 2) / kRes)));
    const int y0 = std::max(0, int(std::floor((r.center.y() - reach + ry_ / 2) / kRes)));
    const int y1 = std::min(ny_ - 1, int(std::ceil((r.center.y() + reach + ry_ / 2) / kRes)));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        double& v = c[static_cast<size_t>(iy * nx_ + ix)];
        if (v > 0) v = std::min(v, distance(r, centre(ix, iy)));
      }
    return c;
  }
  double rx_, ry_;
  int nx_, ny_;
  std::vector<double> clear_;
};

}  // namespace

bool Solid::contains(const sim::Vec3& p) const {
  const sim::Vec3 d = p - center;
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const sim::Vec3 q(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
  return (q.cwiseAbs().array() <= half.array()).all();
}

Obstacle make_obstacle(const FixedObstacle& spec, sim::Rng& rng, const std::string& name) {
  Obstacle o = spec.kind == "table"    ? table(spec, rng)
               : spec.kind == "pillar" ? pillar(spec, rng)
               : spec.kind == "panel"  ? panel(spec, rng)
                                       : box(spec, rng);
  o.name = name;
  o.kind = spec.kind;
  return o;
}

double nearest_obstacle(const std::vector<Obstacle>& obstacles, const Vec2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles) d = std::min(d, distance(o.footprint, p));
  return d;
}

namespace {

[[noreturn]] void too_full(const RandomObstacles& ro, int placed, double rx, double ry) {
  fail(ro.origin, fmt::format("obstacles.random.count = {}: only {} fit in the {} x {} m room with min_gap {} m "
                              "and keep_clear {} m, keeping the floor walkable ({} tries for the next one); "
                              "allowed: fewer obstacles or a smaller min_gap",
                              ro.count, placed, rx, ry, ro.min_gap, ro.keep_clear, kTries));
}

// The lab's way (layout: lab): obstacles come one after another, as the paper's were added 4-6 at
// a time between experiments, each from its own random stream, so that a room of n obstacles is
// the room of n - 4 with four more (the same seed gives nested rooms, like the lab's series). A
// share `group` of them is set against one already standing (tables side by side, a pillar at a
// table's end: how one fills a room with furniture), the rest anywhere at least min_gap from
// the others; an obstacle touching its neighbour (within kTouch) leaves no gap to walk through,
// so gaps are either that or at least min_gap. Most stand square to the walls. The floor must
// stay walkable (WalkGrid), and keep_clear around the sensor free.
constexpr double kTouch = 0.06;  // m
void place_lab(const ScenarioSpec& spec, std::vector<Obstacle>& out, WalkGrid& walk) {
  const RandomObstacles& ro = spec.obstacles.random;
  const double rx = spec.room.size[0], ry = spec.room.size[1];
  const Vec2 sensor(spec.sensor.mount_at[0], spec.sensor.mount_at[1]);
  const size_t fixed = out.size();
  for (int k = 0; k < ro.count; ++k) {
    sim::Rng rng(spec.seed, kLayoutStream + 5000 + static_cast<uint64_t>(k));
    FixedObstacle f;
    f.kind = ro.kinds[static_cast<size_t>(rng.next() % ro.kinds.size())];
    const bool grouped = out.size() > fixed && rng.uniform() < ro.group;
    const bool around = !grouped && rng.uniform() < ro.surround;
    std::optional<Obstacle> chosen;
    for (int attempt = 0; attempt < kTries && !chosen; ++attempt) {
      if (grouped && attempt < kTries / 2) {
        // Against a standing obstacle: one of its four sides, square to it, slid along that side.
        const Obstacle& o = out[fixed + static_cast<size_t>(rng.next() % (out.size() - fixed))];
        const int side = static_cast<int>(rng.next() % 4);
        f.yaw_deg = o.footprint.yaw / sim::kDegToRad + (rng.uniform() < 0.7 ? 0.0 : 90.0);
        sim::Rng shape(spec.seed, kLayoutStream + 1000 + static_cast<uint64_t>(k));
        Obstacle probe = make_obstacle(f, shape, "probe");
        const double c = std::cos(o.footprint.yaw), s = std::sin(o.footprint.yaw);
        const Vec2 ax(c, s), ay(-s, c);
        const bool along_x = side < 2;
        const double sign = side % 2 == 0 ? 1.0 : -1.0;
        // The new one's half extent along the normal of that side, in the anchor's frame.
        const double turn = probe.footprint.yaw - o.footprint.yaw;
        const double hx = std::abs(std::cos(turn)) * probe.footprint.half.x() + std::abs(std::sin(turn)) * probe.footprint.half.y();
        const double hy = std::abs(std::sin(turn)) * probe.footprint.half.x() + std::abs(std::cos(turn)) * probe.footprint.half.y();
        const double gap = rng.uniform(0.0, 0.04);
        const double slide = rng.uniform(-1.0, 1.0);
        const Vec2 at = along_x ? o.footprint.center + ax * sign * (o.footprint.half.x() + hx + gap) +
                                      ay * slide * std::max(0.0, o.footprint.half.y() - 0.5 * hy)
                                : o.footprint.center + ay * sign * (o.footprint.half.y() + hy + gap) +
                                      ax * slide * std::max(0.0, o.footprint.half.x() - 0.5 * hx);
        f.at = {at.x(), at.y()};
      } else if (around) {  // around the sensor: uniform in distance (denser near it) and direction
        const double reach = std::hypot(rx, ry) / 2;
        const double d = rng.uniform(ro.keep_clear, reach), a = rng.uniform(0, 2 * M_PI);
        f.at = {sensor.x() + d * std::cos(a), sensor.y() + d * std::sin(a)};
        f.yaw_deg = rng.uniform() < 0.7 ? (rng.uniform() < 0.5 ? 0.0 : 90.0) + rng.uniform(-4, 4) : rng.uniform(0, 180);
      } else {
        f.at = {rng.uniform(-rx / 2, rx / 2), rng.uniform(-ry / 2, ry / 2)};
        f.yaw_deg = rng.uniform() < 0.7 ? (rng.uniform() < 0.5 ? 0.0 : 90.0) + rng.uniform(-4, 4) : rng.uniform(0, 180);
      }
      sim::Rng shape(spec.seed, kLayoutStream + 1000 + static_cast<uint64_t>(k));
      Obstacle o = make_obstacle(f, shape, fmt::format("{}-r{}", f.kind, k));
      if (!inside_room(o.footprint, rx, ry, 0.05) || distance(o.footprint, sensor) < ro.keep_clear) continue;
      bool ok = true;
      for (const auto& other : out) {
        const double gap = distance(other.footprint, o.footprint);
        ok = ok && gap > 0.0 && (gap <= kTouch || gap >= ro.min_gap);
      }
      if (ok && walk.stays_connected(o.footprint)) chosen = std::move(o);
    }
    if (!chosen) too_full(ro, k, rx, ry);
    walk.add(chosen->footprint);
    out.push_back(std::move(*chosen));
  }
}

// The file's fixed obstacles, each inside the room, below the ceiling and clear of the others.
void place_fixed(const ScenarioSpec& spec, sim::Rng& rng, std::vector<Obstacle>& out) {
  const double rx = spec.room.size[0], ry = spec.room.size[1];
  for (size_t i = 0; i < spec.obstacles.fixed.size(); ++i) {
    const FixedObstacle& f = spec.obstacles.fixed[i];
    Obstacle o = make_obstacle(f, rng, fmt::format("{}-{}", f.kind, i));
    if (!inside_room(o.footprint, rx, ry))
      fail(f.origin,
           fmt::format("obstacles.fixed[{}]: a {} at [{}, {}] does not fit inside the {} x {} m room "
                       "(its footprint is {:.2f} x {:.2f} m)",
                       i, f.kind, f.at[0], f.at[1], rx, ry, 2 * o.footprint.half.x(),
                       2 * o.footprint.half.y()));
    if (o.height >= spec.room.size[2])
      fail(f.origin, fmt::format("obstacles.fixed[{}]: height {} m reaches the ceiling ({} m)", i, o.height,
                                 spec.room.size[2]));
    for (size_t j = 0; j < out.size(); ++j)
      if (distance(out[j].footprint, o.footprint) <= 0.0)
        fail(f.origin, fmt::format("obstacles.fixed[{}] overlaps obstacles.fixed[{}]", i, j));
    out.push_back(std::move(o));
  }
}

}  // namespace

std::vector<Obstacle> place_obstacles(const ScenarioSpec& spec) {
  const double rx = spec.room.size[0], ry = spec.room.size[1];
  sim::Rng rng(spec.seed, kLayoutStream);
  std::vector<Obstacle> out;
  const Vec2 sensor(spec.sensor.mount_at[0], spec.sensor.mount_at[1]);
  place_fixed(spec, rng, out);
  const RandomObstacles& ro = spec.obstacles.random;
  WalkGrid walk(rx, ry);
  for (const auto& o : out) walk.add(o.footprint);
  if (ro.layout == "lab") {
    place_lab(spec, out, walk);
    return out;
  }
  // Random sequential placement that leaves corridors: of up to kCandidates valid positions,
  // take the one whose gap to its nearest neighbour is closest to a corridor width drawn from
  // [min_gap, min_gap + 0.6 m] (a fifth of the obstacles go anywhere valid). Pure random
  // placement jams at about 26 lab obstacles in 10 x 10 m with a 0.5 m gap; this packs the
  // paper's 31 with corridors of 0.5 .. 1.1 m between neighbours.
  // Kinds are drawn first and the big ones placed first, as one packs a room.
  constexpr int kCandidates = 48;
  std::vector<std::string> kinds;
  for (int k = 0; k < ro.count; ++k)
    kinds.push_back(ro.kinds[static_cast<size_t>(rng.next() % ro.kinds.size())]);
  auto rank = [](const std::string& kind) {
    return kind == "table" ? 0 : kind == "panel" ? 1 : kind == "box" ? 2 : 3;
  };
  std::stable_sort(kinds.begin(), kinds.end(),
                   [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  for (int k = 0; k < ro.count; ++k) {
    FixedObstacle f;
    f.kind = kinds[static_cast<size_t>(k)];
    const bool tight = rng.uniform() < 0.8;
    const double corridor = ro.min_gap + rng.uniform(0.0, 0.6);
    std::optional<Obstacle> chosen;
    int attempt = 0;
    while (!chosen && attempt < kTries) {                   // batches of valid candidates, best first
      std::vector<std::pair<double, Obstacle>> candidates;  // (score, obstacle)
      for (; attempt < kTries && static_cast<int>(candidates.size()) < kCandidates; ++attempt) {
        f.at = {rng.uniform(-rx / 2, rx / 2), rng.uniform(-ry / 2, ry / 2)};
        // Like a lab: most obstacles square to the walls, some turned.
        f.yaw_deg = rng.uniform() < 0.6 ? (rng.uniform() < 0.5 ? 0.0 : 90.0) + rng.uniform(-5, 5)
                                        : rng.uniform(0, 180);
        sim::Rng shape(spec.seed, kLayoutStream + 1000 + static_cast<uint64_t>(k));
        Obstacle o = make_obstacle(f, shape, fmt::format("{}-r{}", f.kind, k));
        if (!inside_room(o.footprint, rx, ry, 0.05) || distance(o.footprint, sensor) < ro.keep_clear)
          continue;
        double gap = std::numeric_limits<double>::infinity();
        for (const auto& other : out) gap = std::min(gap, distance(other.footprint, o.footprint));
        if (gap < ro.min_gap) continue;
        // Walls count as neighbours too, so that obstacles also line the walls.
        const double wall = std::min(rx / 2 - std::abs(o.footprint.center.x()) - o.footprint.half.maxCoeff(),
                                     ry / 2 - std::abs(o.footprint.center.y()) - o.footprint.half.maxCoeff());
        const double score = tight ? std::abs(std::min(gap, std::max(0.0, wall)) - corridor) : rng.uniform();
        candidates.emplace_back(score, std::move(o));
      }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      for (auto& c : candidates)
        if (walk.stays_connected(c.second.footprint)) {
          chosen = std::move(c.second);
          break;
        }
    }
    if (!chosen) too_full(ro, k, rx, ry);
    walk.add(chosen->footprint);
    out.push_back(std::move(*chosen));
  }
  return out;
}

}  // namespace storm::scenarios
