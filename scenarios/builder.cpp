#include "scenarios/builder.hpp"

#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "scenarios/free_space.hpp"
#include "scenarios/human.hpp"
#include "scenarios/loader.hpp"
#include "scenarios/quadcopter.hpp"

namespace storm::scenarios {

using sim::Vec3;

namespace {

constexpr uint64_t kActorStream = 1ULL << 51;  // RNG streams of the actors (per actor index)
constexpr double kTrajectoryMargin = 0.5;      // s of trajectory beyond the last frame

float reflectivity_of(const std::string& kind) {
  if (kind == "pillar") return 0.35f;  // foam
  if (kind == "panel") return 0.4f;
  return 0.5f;
}

// The sensor's platform as an obstacle for walkers and flyers: nobody walks through it.
Obstacle sensor_keep_out(const SensorSpec& s) {
  Obstacle o;
  o.name = "sensor";
  o.kind = "sensor";
  o.footprint = {Vec2(s.mount_at[0], s.mount_at[1]), Vec2(s.keep_out, s.keep_out), 0.0};
  o.height = s.mount_at[2] + 0.2;
  for (const auto& p : s.waypoints) o.height = std::max(o.height, p[2] + 0.2);
  return o;
}

sim::SensorRig make_rig(const ScenarioSpec& spec, const std::vector<Obstacle>& obstacles, double t_end) {
  const SensorSpec& s = spec.sensor;
  const Vec3 at(s.mount_at[0], s.mount_at[1], s.mount_at[2]);
  const double rx = spec.room.size[0], ry = spec.room.size[1], rz = spec.room.size[2];
  auto inside = [&](const Vec3& p, const std::string& what) {
    if (std::abs(p.x()) >= rx / 2 - 0.1 || std::abs(p.y()) >= ry / 2 - 0.1 || p.z() <= 0.05 ||
        p.z() >= rz - 0.05)
      fail(s.origin,
           fmt::format("{} [{}, {}, {}] is outside the {} x {} x {} m room (allowed: 0.1 m inside the walls)",
                       what, p.x(), p.y(), p.z(), rx, ry, rz));
    for (const auto& o : obstacles)
      if (p.z() < o.height + 0.05 && distance(o.footprint, p.head<2>()) < 0.1)
        fail(s.origin, fmt::format("{} [{}, {}, {}] is inside obstacle {} (a {})", what, p.x(), p.y(), p.z(),
                                   o.name, o.kind));
  };
  inside(at, "sensor.mount.at");
  const sim::Pose mount =
      sim::make_pose(at, s.mount_rpy_deg[0] * sim::kDegToRad, s.mount_rpy_deg[1] * sim::kDegToRad,
                     s.mount_rpy_deg[2] * sim::kDegToRad);
  sim::SensorRig rig;
  if (s.motion == "static") {
    rig.platform = std::make_shared<sim::StaticTrajectory>(mount, "sensor", 0.0, t_end);
  } else if (s.motion == "hover") {
    rig.platform = std::make_shared<sim::HoverTrajectory>(mount, s.hover_amplitude, 0.0, t_end, "sensor");
  } else if (s.motion == "flight") {
    sim::FlightPlan plan;
    plan.points = {at};
    for (size_t i = 0; i < s.waypoints.size(); ++i) {
      const Vec3 p(s.waypoints[i][0], s.waypoints[i][1], s.waypoints[i][2]);
      const std::string what = fmt::format("sensor.motion.points[{}]", i);
      inside(p, what);
      if (std::max(std::abs(p.x() - at.x()), std::abs(p.y() - at.y())) > s.keep_out + 1e-9)
        fail(s.origin, fmt::format("{} [{}, {}, {}] is {:.2f} m from sensor.mount.at: a flight stays within "
                                   "sensor.keep_out ({} m, the square walkers keep off) of it",
                                   what, p.x(), p.y(), p.z(),
                                   std::max(std::abs(p.x() - at.x()), std::abs(p.y() - at.y())), s.keep_out));
      if ((p - plan.points.back()).norm() < 1e-6)
        fail(s.origin, fmt::format("sensor.motion.points[{}] repeats the point before it", i));
      // The leg to it must stay clear of the obstacles too.
      for (int k = 1; k < 20; ++k)
        inside(plan.points.back() + (p - plan.points.back()) * (k / 20.0), "the leg to " + what + ", at");
      plan.points.push_back(p);
    }
    plan.speed = s.waypoint_speed;
    plan.max_accel = s.max_accel;
    plan.loop = s.loop;
    plan.heading = s.heading == "path"   ? sim::FlightPlan::Heading::path
                   : s.heading == "spin" ? sim::FlightPlan::Heading::spin
                                         : sim::FlightPlan::Heading::fixed;
    plan.yaw_rate = s.yaw_rate_deg * sim::kDegToRad;
    plan.yaw0 = s.mount_rpy_deg[2] * sim::kDegToRad;
    plan.hover = s.hover_amplitude;
    plan.seed = spec.seed;
    plan.tilt = s.tilt;
    rig.platform = std::make_shared<sim::FlightPlanTrajectory>(plan, 0.0, t_end, "sensor");
    // The mount's roll and pitch relative to the airframe; its yaw is the plan's heading.
    rig.T_platform_sensor.linear() =
        sim::make_pose(Vec3::Zero(), s.mount_rpy_deg[0] * sim::kDegToRad, s.mount_rpy_deg[1] * sim::kDegToRad, 0)
            .linear();
  } else {
    std::vector<Vec3> pts{at};
    for (size_t i = 0; i < s.waypoints.size(); ++i) {
      const Vec3 p(s.waypoints[i][0], s.waypoints[i][1], s.waypoints[i][2]);
      inside(p, fmt::format("sensor.motion.points[{}]", i));
      if ((p - pts.back()).norm() < 1e-6)
        fail(s.origin, fmt::format("sensor.motion.points[{}] repeats the point before it", i));
      pts.push_back(p);
    }
    rig.platform =
        std::make_shared<sim::WaypointTrajectory>(pts, s.waypoint_speed, false, 0.0, t_end, "sensor");
    rig.T_platform_sensor.linear() = mount.linear();
  }
  return rig;
}

// A route visiting the points in order, each leg planned through free space.
std::vector<Vec2> plan_route(const FreeSpace& space, const std::vector<Vec2>& points,
                             const std::vector<Origin>& origins, const std::string& who) {
  std::vector<Vec2> route{points.front()};
  for (size_t i = 1; i < points.size(); ++i) {
    const auto leg = space.plan(route.back(), points[i]);
    if (!leg)
      fail(
          origins[std::min(i, origins.size() - 1)],
          fmt::format(
              "{}: waypoint [{:.2f}, {:.2f}] cannot be reached from [{:.2f}, {:.2f}] without passing through "
              "an obstacle (walkers keep {:.2f} m from obstacles and walls)",
              who, points[i].x(), points[i].y(), route.back().x(), route.back().y(), space.clearance()));
    route.insert(route.end(), leg->begin() + 1, leg->end());
  }
  return route;
}

void check_free(const FreeSpace& space, const Vec2& p, const Origin& origin, const std::string& what) {
  if (!space.free(p))
    fail(origin,
         fmt::format("{} [{:.2f}, {:.2f}] is not free: it must be at least {:.2f} m from every obstacle and "
                     "wall (it is {:.2f} m)",
                     what, p.x(), p.y(), space.clearance(), space.clearance_at(p)));
}

// An actor's waypoints on the floor, each checked free for it.
std::pair<std::vector<Vec2>, std::vector<Origin>> floor_waypoints(const FreeSpace& space, const ActorSpec& a,
                                                                  const std::string& who) {
  std::vector<Vec2> points;
  for (size_t k = 0; k < a.path.points.size(); ++k) {
    points.emplace_back(a.path.points[k][0], a.path.points[k][1]);
    check_free(space, points.back(), a.path.point_origins[k], fmt::format("{}.path.points[{}]", who, k));
  }
  return {points, a.path.point_origins};
}

}  // namespace

double walking_clearance(double height, double build) { return human_half_width({height, build}) + 0.08; }

uint64_t BuiltScenario::frames() const {
  return static_cast<uint64_t>(std::floor(spec.duration * sim_config.sensor.frame_rate + 1e-9));
}

// Where a roaming actor has been, on a 1 m grid of the floor. Of a few valid next goals it takes
// the one in the least visited cell, so that a run covers the room evenly, as a walker or a pilot
// in the lab goes everywhere, and runs of different seeds spend like times near and far.
class Coverage {
 public:
  Coverage(double rx, double ry) : rx_(rx), ry_(ry), nx_(cells(rx)), ny_(cells(ry)), n_(static_cast<size_t>(nx_ * ny_), 0) {}
  [[nodiscard]] int visits(const Vec2& p) const { return n_[index(p)]; }
  void add_segment(const Vec2& a, const Vec2& b) {
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.25));
    for (int k = 1; k <= steps; ++k) ++n_[index(a + (b - a) * (static_cast<double>(k) / steps))];
  }
  static constexpr int kCandidates = 6;

 private:
  static int cells(double size) { return std::max(1, static_cast<int>(std::ceil(size))); }
  [[nodiscard]] size_t index(const Vec2& p) const {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x() + rx_ / 2) / rx_ * nx_)), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y() + ry_ / 2) / ry_ * ny_)), 0, ny_ - 1);
    return static_cast<size_t>(iy * nx_ + ix);
  }
  double rx_, ry_;
  int nx_, ny_;
  std::vector<int> n_;
};

// A pilot's flight for the whole run (path.type roam): random waypoints as for `random` (in the
// altitude band, >= 2 m apart, turning by at most 120 degrees, the chord and the finished curve
// segment clear), drawn until the timed flight lasts past the end of the run; of every
// Coverage::kCandidates valid waypoints the one in the least visited part of the room is flown to.
// A quadcopter that finds no way on (a corner, a dead end among obstacles) turns back, as a pilot does: after 300
// rejected draws shorter legs and tighter turns are allowed, after 3000 the last waypoint is given
// up (then two, four, ... while that does not get it out). One attempt, from a random start;
// `complete`: it lasts past the end.
template <typename Clear, typename SegmentClear>
std::vector<Vec3> roam_attempt(const ActorSpec& a, sim::Rng& rng, double rx, double ry, double zmax,
                               const Clear& clear_point, const SegmentClear& segment_clear, double t_end,
                               bool& complete) {
  complete = false;
  std::vector<Vec3> wp;
  int stuck = 0, backtracks = 0;
  size_t farthest = 0;
  Coverage seen(rx, ry);
  std::vector<Vec3> candidates;
  for (int tries = 0; tries < 400000; ++tries) {
    // Done when the flight lasts past the end and its last segment (its far end mirrored) is clear.
    if (wp.size() >= 4 && stuck == 0 && segment_clear(wp, wp.size() - 2)) {
      const FlightPath f = time_flight(wp, a.max_speed, a.max_accel, a.start);
      if (f.t0 + f.dt * static_cast<double>(f.p.size()) > t_end + 1.0) {
        complete = true;
        break;
      }
    }
    // Waypoints keep 0.15 m inside the altitude band: the curve through them swings a little wider.
    const double z_in = std::min(0.15, 0.25 * (zmax - a.altitude[0]));
    // ... and 0.5 m inside the walls' margin, for the same reason.
    const double hx = std::max(0.1, rx / 2 - kQuadRadius - a.wall_margin - 0.5),
                 hy = std::max(0.1, ry / 2 - kQuadRadius - a.wall_margin - 0.5);
    const Vec3 p(rng.uniform(-hx, hx), rng.uniform(-hy, hy), rng.uniform(a.altitude[0] + z_in, zmax - z_in));
    ++stuck;
    if (stuck > 3000 && wp.size() > 2) {
      // Back out of the dead end: one waypoint, then two, four, ... while no progress is made.
      for (int k = 0; k < (1 << std::min(backtracks, 4)) && wp.size() > 2; ++k) wp.pop_back();
      ++backtracks;
      candidates.clear();  // they were drawn for the waypoints given up
      stuck = 0;
      continue;
    }
    // Legs of at least 2 m turning by at most 120 degrees; when stuck, shorter legs (1.2 m) and
    // tighter turns (150 degrees after 300 draws, 165 after 1500: still flyable at the speed limit
    // the curve's curvature sets).
    const double min_leg = stuck <= 300 ? 2.0 : 1.2;
    const double min_cos = stuck <= 300 ? -0.5 : stuck <= 1500 ? -0.866 : -0.966;
    if (!clear_point(p) || (!wp.empty() && (p - wp.back()).norm() < min_leg)) continue;
    if (wp.size() >= 2) {
      const Vec3 d_in = wp.back() - wp[wp.size() - 2], d_out = p - wp.back();
      if (d_in.dot(d_out) < min_cos * d_in.norm() * d_out.norm()) continue;
    }
    bool chord = true;
    for (int k = 1; chord && !wp.empty() && k < 20; ++k) chord = clear_point(wp.back() + (p - wp.back()) * (k / 20.0));
    if (!chord) continue;
    wp.push_back(p);
    const bool ok = wp.size() < 3 || segment_clear(wp, wp.size() - 3);
    wp.pop_back();
    if (!ok) continue;
    candidates.push_back(p);
    if (wp.empty() || static_cast<int>(candidates.size()) >= Coverage::kCandidates || stuck > 300) {
      const auto best = std::min_element(candidates.begin(), candidates.end(), [&](const Vec3& x, const Vec3& y) {
        return seen.visits(x.template head<2>()) < seen.visits(y.template head<2>());
      });
      if (!wp.empty()) seen.add_segment(wp.back().template head<2>(), best->template head<2>());
      wp.push_back(*best);
      candidates.clear();
      stuck = 0;
      if (wp.size() > farthest) farthest = wp.size(), backtracks = 0;
    }
  }
  return wp;
}

// A pilot's flight for the whole run: up to five attempts from other starts (one that begins in a
// pocket the obstacles close may not get out), the first that lasts, else the longest.
template <typename Clear, typename SegmentClear>
std::vector<Vec3> roam_flight(const ActorSpec& a, sim::Rng& rng, double rx, double ry, double zmax,
                              const Clear& clear_point, const SegmentClear& segment_clear, double t_end,
                              const std::string& who) {
  std::vector<Vec3> wp;
  double longest = -1;
  for (int attempt = 0; attempt < 5; ++attempt) {
    bool complete = false;
    auto got = roam_attempt(a, rng, rx, ry, zmax, clear_point, segment_clear, t_end, complete);
    while (got.size() >= 2 && !segment_clear(got, got.size() - 2)) got.pop_back();
    const double lasts = got.size() >= 2 ? [&] {
      const FlightPath f = time_flight(got, a.max_speed, a.max_accel, a.start);
      return f.dt * static_cast<double>(f.p.size());
    }() : 0.0;
    if (lasts > longest) longest = lasts, wp = std::move(got);
    if (complete) break;
  }
  if (wp.size() < 2)
    fail(a.path.origin, fmt::format("{}: no flight clear of the obstacles found; allowed: fewer obstacles or a "
                                    "wider altitude range",
                                    who));
  return wp;
}

BuiltScenario build_scenario(const ScenarioSpec& in, std::optional<uint64_t> seed) {
  BuiltScenario b{in, {}, sim::World(), {}, {}};
  ScenarioSpec& spec = b.spec;
  if (seed) spec.seed = *seed;
  const double t_end = spec.duration + kTrajectoryMargin;
  const double rx = spec.room.size[0], ry = spec.room.size[1];
  b.obstacles = place_obstacles(spec);
  b.world.set_room(Vec3(rx, ry, spec.room.size[2]), 0.6f, "room");
  for (const auto& o : b.obstacles)
    b.world.add_obstacle(o.name, o.mesh, o.footprint, o.height, reflectivity_of(o.kind));
  b.rig = make_rig(spec, b.obstacles, t_end);

  sim::SimulatorConfig& cfg = b.sim_config;
  cfg.seed = spec.seed;
  cfg.sensor.range_sigma = spec.sensor.range_sigma;
  cfg.sensor.angle_sigma_deg = spec.sensor.angle_sigma_deg;
  cfg.sensor.dropout = spec.sensor.dropout;
  cfg.velocity_sigma = spec.sensor.velocity_sigma;
  if (spec.sensor.odometry == "estimated") {
    cfg.odometry.estimated = true;
    cfg.odometry.position_sigma = spec.sensor.position_sigma;
    cfg.odometry.yaw_sigma = spec.sensor.yaw_sigma_deg * sim::kDegToRad;
    cfg.odometry.drift = spec.sensor.drift;
    cfg.odometry.yaw_drift = spec.sensor.yaw_drift_deg * sim::kDegToRad;
    cfg.odometry.latency = spec.sensor.latency;
  }

  std::vector<Obstacle> keep_out = b.obstacles;
  keep_out.push_back(sensor_keep_out(spec.sensor));

  // People: routes on the free floor, walked together so that they avoid each other.
  std::vector<size_t> humans;
  std::vector<HumanShape> shapes;
  std::vector<Walker> walkers;
  double max_half = 0;
  for (size_t i = 0; i < spec.actors.size(); ++i) {
    if (spec.actors[i].kind != "human") continue;
    sim::Rng rng(spec.seed, kActorStream + i);
    shapes.push_back({spec.actors[i].height, rng.uniform(0.9, 1.15)});
    max_half = std::max(max_half, human_half_width(shapes.back()));
    humans.push_back(i);
  }
  if (!humans.empty()) {
    const FreeSpace space(rx, ry, keep_out, max_half + 0.08);  // as walking_clearance()
    // Shared by the roaming walkers: each heads for where nobody has been yet, so that people
    // spread over the room rather than walk in a bunch (the lab's people kept their distance).
    Coverage seen(rx, ry);
    for (size_t h = 0; h < humans.size(); ++h) {
      const ActorSpec& a = spec.actors[humans[h]];
      const std::string who = fmt::format("actors[{}] (human)", humans[h]);
      sim::Rng rng(spec.seed, kActorStream + 1000 + humans[h]);
      std::vector<Vec2> points;
      std::vector<Origin> origins;
      if (a.path.type == "waypoints") {
        std::tie(points, origins) = floor_waypoints(space, a, who);
        if (a.path.loop) {
          points.push_back(points.front());
          origins.push_back(a.path.point_origins.front());
        }
      } else {
        // random: goals+1 points; roam: goals until the person has walked the whole run (the
        // straight lines between them add up to 1.6 x the distance walked at full speed).
        const bool roam = a.path.type == "roam";
        const double need = 1.6 * a.speed * std::max(0.0, t_end - a.start) + 3.0;
        double planned = 0;
        for (int k = 0; roam ? (planned < need && k < 1000) : k <= a.path.goals; ++k) {
          std::optional<Vec2> p;
          std::vector<Vec2> candidates;  // roam: of a few valid goals, the least visited
          for (int attempt = 0; attempt < 200 && (roam ? static_cast<int>(candidates.size()) < Coverage::kCandidates
                                                               : !p);
               ++attempt) {
            p = space.random_free(rng, 0.1);
            if (p && !points.empty() && (!space.plan(points.back(), *p) || (*p - points.back()).norm() < 1.5))
              p.reset();
            if (roam && p) candidates.push_back(*p);
            if (roam && points.empty() && p) break;
          }
          if (roam && !candidates.empty()) {
            p = *std::min_element(candidates.begin(), candidates.end(),
                                  [&](const Vec2& x, const Vec2& y) { return seen.visits(x) < seen.visits(y); });
            if (!points.empty()) seen.add_segment(points.back(), *p);
          }
          if (p && !points.empty()) planned += (*p - points.back()).norm();
          if (!p)
            fail(a.path.origin,
                 fmt::format("{}: no reachable free goal found (the room is too full for a person)", who));
          points.push_back(*p);
          origins.push_back(a.path.origin);
        }
      }
      Walker w;
      w.route = plan_route(space, points, origins, who);
      w.loop = a.path.type == "waypoints" && a.path.loop;
      w.speed = a.speed;
      w.start = a.start;
      walkers.push_back(std::move(w));
    }
    const auto paths = simulate_walkers(walkers, space, t_end);
    for (size_t h = 0; h < humans.size(); ++h) {
      sim::Body body = make_human(fmt::format("human-{}", humans[h]), shapes[h],
                                  std::make_shared<WalkPath>(paths[h]), t_end);
      body.appear = paths[h].appear;
      b.world.add_body(std::move(body));
    }
  }

  // Quadcopters and boxes, in the order of the file.
  for (size_t i = 0; i < spec.actors.size(); ++i) {
    const ActorSpec& a = spec.actors[i];
    const std::string who = fmt::format("actors[{}] ({})", i, a.kind);
    sim::Rng rng(spec.seed, kActorStream + 2000 + i);
    if (a.kind == "quadcopter") {
      const double inset = kQuadRadius + a.wall_margin;
      const double zmax = std::min(a.altitude[1], spec.room.size[2] - 0.3);
      if (a.altitude[0] >= zmax)
        fail(a.origin, fmt::format("{}: altitude [{}, {}] m leaves no room below the {} m ceiling", who,
                                   a.altitude[0], a.altitude[1], spec.room.size[2]));
      auto clear_point = [&](const Vec3& p) {
        if (std::abs(p.x()) > rx / 2 - inset || std::abs(p.y()) > ry / 2 - inset) return false;
        for (const auto& o : keep_out)
          if (p.z() - o.height < 0.35 && distance(o.footprint, p.head<2>()) < kQuadRadius + 0.25)
            return false;
        return true;
      };
      std::optional<FlightPath> flight;
      if (a.path.type == "waypoints") {
        std::vector<Vec3> wp;
        for (size_t k = 0; k < a.path.points.size(); ++k) {
          const auto& q = a.path.points[k];
          wp.emplace_back(q[0], q[1], q[2]);
          if (!clear_point(wp.back()))
            fail(a.path.point_origins[k],
                 fmt::format("{}.path.points[{}] [{}, {}, {}] is too close to an obstacle, the "
                             "sensor or a wall for a {:.2f} m wide quadcopter",
                             who, k, q[0], q[1], q[2], 2 * kQuadRadius));
        }
        flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
        if (a.path.loop) {
          // Lap after lap until the scenario ends.
          const std::vector<Vec3> lap = wp;
          wp.push_back(lap.front());
          flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
          for (int laps = 1; laps < 1000 && flight->t0 + flight->dt * double(flight->p.size()) < t_end;
               ++laps) {
            wp.insert(wp.end(), lap.begin() + 1, lap.end());
            wp.push_back(lap.front());
            flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
          }
        }
        if (flight_clearance(*flight, keep_out, 0.3, t_end) < kQuadRadius + 0.05)
          fail(a.path.origin,
               fmt::format("{}: the smooth flight through these waypoints passes within {:.2f} m of an "
                           "obstacle (allowed: at least {:.2f} m)",
                           who, flight_clearance(*flight, keep_out, 0.3, t_end), kQuadRadius + 0.05));
      } else {
        // Waypoints one at a time: a candidate is kept when the curve segment it completes (the
        // spline between the two waypoints before it) stays clear, so one bad stretch costs one
        // redraw, not the whole flight.
        auto segment_clear = [&](const std::vector<Vec3>& wp, size_t seg) {
          for (int k = 0; k <= 40; ++k) {
            const Vec3 q = spline_point(wp, seg, k / 40.0);
            if (!clear_point(q) || q.z() < a.altitude[0] - 0.1 || q.z() > zmax + 0.1) return false;
          }
          return true;
        };
        std::vector<Vec3> wp;
        int tries = 0, misses = 0;
        if (a.path.type == "roam") {
          wp = roam_flight(a, rng, rx, ry, zmax, clear_point, segment_clear, t_end, who);
          tries = 1 << 30;  // done: skip the fixed-count draw below
        }
        while (static_cast<int>(wp.size()) <= a.path.goals && tries < 50000) {
          ++tries;
          const Vec3 p(rng.uniform(-rx / 2, rx / 2), rng.uniform(-ry / 2, ry / 2),
                       rng.uniform(a.altitude[0], zmax));
          if (!clear_point(p) || (!wp.empty() && (p - wp.back()).norm() < 2.0)) continue;
          if (wp.size() >= 2) {  // no hairpins: turn by at most 120 degrees at a waypoint
            const Vec3 d_in = wp.back() - wp[wp.size() - 2], d_out = p - wp.back();
            if (d_in.dot(d_out) < -0.5 * d_in.norm() * d_out.norm()) continue;
          }
          bool chord = true;  // the straight line there must be clear: the curve stays near it
          for (int k = 1; chord && !wp.empty() && k < 20; ++k)
            chord = clear_point(wp.back() + (p - wp.back()) * (k / 20.0));
          if (!chord) continue;
          wp.push_back(p);
          if (wp.size() >= 3 && !segment_clear(wp, wp.size() - 3)) {
            wp.pop_back();
            if (++misses > 100 && wp.size() > 1) {  // a dead end: step back one waypoint
              wp.pop_back();
              misses = 0;
            }
            continue;
          }
          misses = 0;
        }
        // The last segment (its far end mirrored) must be clear too; drop waypoints until it is.
        while (wp.size() >= 2 && !segment_clear(wp, wp.size() - 2)) wp.pop_back();
        if (wp.size() < 2)
          fail(a.path.origin,
               fmt::format("{}: no flight clear of the obstacles found; allowed: fewer obstacles or a "
                           "wider altitude range",
                           who));
        flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
      }
      sim::Body body =
          make_quadcopter(fmt::format("quadcopter-{}", i), std::make_shared<FlightPath>(*flight), t_end);
      body.appear = a.start;
      b.world.add_body(std::move(body));
    } else if (a.kind == "box") {
      const double half = 0.5 * std::hypot(a.size[0], a.size[1]);
      const FreeSpace space(rx, ry, keep_out, half + 0.05);
      std::vector<Vec2> points;
      std::vector<Origin> origins;
      if (a.path.type == "waypoints") {
        std::tie(points, origins) = floor_waypoints(space, a, who);
      } else {
        for (int k = 0; k <= a.path.goals; ++k) {
          const auto p = space.random_free(rng);
          if (!p) fail(a.path.origin, who + ": no free goal found");
          points.push_back(*p);
          origins.push_back(a.path.origin);
        }
      }
      std::vector<Vec2> route = plan_route(space, points, origins, who);
      if (a.path.loop) {
        const auto back =
            plan_route(space, {route.back(), route.front()}, {origins.front(), origins.front()}, who);
        route.insert(route.end(), back.begin() + 1, back.end() - 1);
      }
      std::vector<Vec3> pts;
      for (const auto& p : route)
        if (pts.empty() || (Vec3(p.x(), p.y(), a.size[2] / 2) - pts.back()).norm() > 1e-6)
          pts.emplace_back(p.x(), p.y(), a.size[2] / 2);
      if (pts.size() < 2) pts.push_back(pts.back() + Vec3(1e-3, 0, 0));
      sim::Body body;
      body.name = fmt::format("box-{}", i);
      body.kind = "box";
      body.parts.push_back(
          {"box", sim::make_box(Vec3(a.size[0], a.size[1], a.size[2])),
           std::make_shared<sim::WaypointTrajectory>(pts, a.speed, a.path.loop, a.start, t_end, body.name)});
      body.appear = a.start;
      b.world.add_body(std::move(body));
    }
  }
  return b;
}

}  // namespace storm::scenarios
