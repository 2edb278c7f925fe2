// Quadcopters: smooth flights clear of the obstacles, the sensor, the walls and the ceiling
// (actor_paths.hpp).
#include <optional>

#include <fmt/format.h>

#include "scenarios/actor_paths.hpp"
#include "scenarios/loader.hpp"
#include "scenarios/quadcopter.hpp"

namespace storm::scenarios {

using sim::Vec3;

namespace {

// Where a quadcopter may be: inside the walls' margin, in its altitude band, a rotor's reach from
// every obstacle it could hit.
struct Airspace {
  double rx = 0, ry = 0, inset = 0;  // room, and the margin kept from the walls
  double z_lo = 0, z_hi = 0;         // its altitude band
  const std::vector<Obstacle>* keep_out = nullptr;

  [[nodiscard]] bool clear(const Vec3& p) const {
    if (std::abs(p.x()) > rx / 2 - inset || std::abs(p.y()) > ry / 2 - inset) return false;
    for (const auto& o : *keep_out)
      if (p.z() - o.height < 0.35 && distance(o.footprint, p.head<2>()) < kQuadRadius + 0.25) return false;
    return true;
  }
  // The curve segment `seg` of the spline through `wp` (between the two waypoints before it) clear.
  [[nodiscard]] bool segment_clear(const std::vector<Vec3>& wp, size_t seg) const {
    for (int k = 0; k <= 40; ++k) {
      const Vec3 q = spline_point(wp, seg, k / 40.0);
      if (!clear(q) || q.z() < z_lo - 0.1 || q.z() > z_hi + 0.1) return false;
    }
    return true;
  }
  // The straight line from `a` to `b` clear: the curve stays near it.
  [[nodiscard]] bool chord_clear(const Vec3& a, const Vec3& b) const {
    for (int k = 1; k < 20; ++k)
      if (!clear(a + (b - a) * (k / 20.0))) return false;
    return true;
  }
};

[[noreturn]] void no_flight(const ActorSpec& a, const std::string& who) {
  fail(a.path.origin, fmt::format("{}: no flight clear of the obstacles found; allowed: fewer obstacles or a "
                                  "wider altitude range",
                                  who));
}

// A pilot's flight for the whole run (path.type roam): random waypoints as for `random` (in the
// altitude band, >= 2 m apart, turning by at most 120 degrees, the chord and the finished curve
// segment clear), drawn until the timed flight lasts past the end of the run; of every
// Coverage::kCandidates valid waypoints the one in the least visited part of the room is flown to.
// A quadcopter that finds no way on (a corner, a dead end among obstacles) turns back, as a pilot
// does: after 300 rejected draws shorter legs and tighter turns are allowed, after 3000 the last
// waypoint is given up (then two, four, ... while that does not get it out). One attempt, from a
// random start; `complete`: it lasts past the end.
// Long: one draw loop whose counters (stuck, backtracks, candidates) steer each other.
std::vector<Vec3> roam_attempt(const ActorSpec& a, sim::Rng& rng, const Airspace& air, double t_end, bool& complete) {
  complete = false;
  std::vector<Vec3> wp;
  int stuck = 0, backtracks = 0;
  size_t farthest = 0;
  Coverage seen(air.rx, air.ry);
  std::vector<Vec3> candidates;
  for (int tries = 0; tries < 400000; ++tries) {
    // Done when the flight lasts past the end and its last segment (its far end mirrored) is clear.
    if (wp.size() >= 4 && stuck == 0 && air.segment_clear(wp, wp.size() - 2)) {
      const FlightPath f = time_flight(wp, a.max_speed, a.max_accel, a.start);
      if (f.t0 + f.dt * static_cast<double>(f.p.size()) > t_end + 1.0) {
        complete = true;
        break;
      }
    }
    // Waypoints keep 0.15 m inside the altitude band: the curve through them swings a little wider.
    const double z_in = std::min(0.15, 0.25 * (air.z_hi - a.altitude[0]));
    // ... and 0.5 m inside the walls' margin, for the same reason.
    const double hx = std::max(0.1, air.rx / 2 - kQuadRadius - a.wall_margin - 0.5),
                 hy = std::max(0.1, air.ry / 2 - kQuadRadius - a.wall_margin - 0.5);
    const Vec3 p(rng.uniform(-hx, hx), rng.uniform(-hy, hy), rng.uniform(a.altitude[0] + z_in, air.z_hi - z_in));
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
    if (!air.clear(p) || (!wp.empty() && (p - wp.back()).norm() < min_leg)) continue;
    if (wp.size() >= 2) {
      const Vec3 d_in = wp.back() - wp[wp.size() - 2], d_out = p - wp.back();
      if (d_in.dot(d_out) < min_cos * d_in.norm() * d_out.norm()) continue;
    }
    if (!wp.empty() && !air.chord_clear(wp.back(), p)) continue;
    wp.push_back(p);
    const bool ok = wp.size() < 3 || air.segment_clear(wp, wp.size() - 3);
    wp.pop_back();
    if (!ok) continue;
    candidates.push_back(p);
    if (wp.empty() || static_cast<int>(candidates.size()) >= Coverage::kCandidates || stuck > 300) {
      const auto best = std::min_element(candidates.begin(), candidates.end(), [&](const Vec3& x, const Vec3& y) {
        return seen.visits(x.head<2>()) < seen.visits(y.head<2>());
      });
      if (!wp.empty()) seen.add_segment(wp.back().head<2>(), best->head<2>());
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
std::vector<Vec3> roam_flight(const ActorSpec& a, sim::Rng& rng, const Airspace& air, double t_end,
                              const std::string& who) {
  std::vector<Vec3> wp;
  double longest = -1;
  for (int attempt = 0; attempt < 5; ++attempt) {
    bool complete = false;
    auto got = roam_attempt(a, rng, air, t_end, complete);
    while (got.size() >= 2 && !air.segment_clear(got, got.size() - 2)) got.pop_back();
    const double lasts = got.size() >= 2 ? [&] {
      const FlightPath f = time_flight(got, a.max_speed, a.max_accel, a.start);
      return f.dt * static_cast<double>(f.p.size());
    }() : 0.0;
    if (lasts > longest) longest = lasts, wp = std::move(got);
    if (complete) break;
  }
  if (wp.size() < 2) no_flight(a, who);
  return wp;
}

// path.type random: goals + 1 waypoints one at a time; a candidate is kept when the curve segment
// it completes (the spline between the two waypoints before it) stays clear, so one bad stretch
// costs one redraw, not the whole flight.
std::vector<Vec3> random_flight(const ActorSpec& a, sim::Rng& rng, const Airspace& air) {
  std::vector<Vec3> wp;
  int tries = 0, misses = 0;
  while (static_cast<int>(wp.size()) <= a.path.goals && tries < 50000) {
    ++tries;
    const Vec3 p(rng.uniform(-air.rx / 2, air.rx / 2), rng.uniform(-air.ry / 2, air.ry / 2),
                 rng.uniform(a.altitude[0], air.z_hi));
    if (!air.clear(p) || (!wp.empty() && (p - wp.back()).norm() < 2.0)) continue;
    if (wp.size() >= 2) {  // no hairpins: turn by at most 120 degrees at a waypoint
      const Vec3 d_in = wp.back() - wp[wp.size() - 2], d_out = p - wp.back();
      if (d_in.dot(d_out) < -0.5 * d_in.norm() * d_out.norm()) continue;
    }
    if (!wp.empty() && !air.chord_clear(wp.back(), p)) continue;
    wp.push_back(p);
    if (wp.size() >= 3 && !air.segment_clear(wp, wp.size() - 3)) {
      wp.pop_back();
      if (++misses > 100 && wp.size() > 1) {  // a dead end: step back one waypoint
        wp.pop_back();
        misses = 0;
      }
      continue;
    }
    misses = 0;
  }
  return wp;
}

// path.type waypoints: the file's points, each clear; with loop, lap after lap until the
// scenario ends; the smooth flight through them must keep its distance from the obstacles.
FlightPath waypoint_flight(const ActorSpec& a, const Airspace& air, const std::string& who, double t_end) {
  std::vector<Vec3> wp;
  for (size_t k = 0; k < a.path.points.size(); ++k) {
    const auto& q = a.path.points[k];
    wp.emplace_back(q[0], q[1], q[2]);
    if (!air.clear(wp.back()))
      fail(a.path.point_origins[k],
           fmt::format("{}.path.points[{}] [{}, {}, {}] is too close to an obstacle, the "
                       "sensor or a wall for a {:.2f} m wide quadcopter",
                       who, k, q[0], q[1], q[2], 2 * kQuadRadius));
  }
  FlightPath flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
  if (a.path.loop) {
    const std::vector<Vec3> lap = wp;
    wp.push_back(lap.front());
    flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
    for (int laps = 1; laps < 1000 && flight.t0 + flight.dt * double(flight.p.size()) < t_end; ++laps) {
      wp.insert(wp.end(), lap.begin() + 1, lap.end());
      wp.push_back(lap.front());
      flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
    }
  }
  const double clearance = flight_clearance(flight, *air.keep_out, 0.3, t_end);
  if (clearance < kQuadRadius + 0.05)
    fail(a.path.origin, fmt::format("{}: the smooth flight through these waypoints passes within {:.2f} m of an "
                                    "obstacle (allowed: at least {:.2f} m)",
                                    who, clearance, kQuadRadius + 0.05));
  return flight;
}

}  // namespace

void add_quadcopter(BuiltScenario& b, size_t i, const std::vector<Obstacle>& keep_out, double t_end) {
  const ScenarioSpec& spec = b.spec;
  const ActorSpec& a = spec.actors[i];
  const std::string who = fmt::format("actors[{}] ({})", i, a.kind);
  sim::Rng rng(spec.seed, kActorStream + 2000 + i);
  Airspace air;
  air.rx = spec.room.size[0];
  air.ry = spec.room.size[1];
  air.inset = kQuadRadius + a.wall_margin;
  air.z_lo = a.altitude[0];
  air.z_hi = std::min(a.altitude[1], spec.room.size[2] - 0.3);
  air.keep_out = &keep_out;
  if (a.altitude[0] >= air.z_hi)
    fail(a.origin, fmt::format("{}: altitude [{}, {}] m leaves no room below the {} m ceiling", who, a.altitude[0],
                               a.altitude[1], spec.room.size[2]));
  std::optional<FlightPath> flight;
  if (a.path.type == "waypoints") {
    flight = waypoint_flight(a, air, who, t_end);
  } else {
    std::vector<Vec3> wp = a.path.type == "roam" ? roam_flight(a, rng, air, t_end, who) : random_flight(a, rng, air);
    // The last segment (its far end mirrored) must be clear too; drop waypoints until it is.
    while (wp.size() >= 2 && !air.segment_clear(wp, wp.size() - 2)) wp.pop_back();
    if (wp.size() < 2) no_flight(a, who);
    flight = time_flight(wp, a.max_speed, a.max_accel, a.start);
  }
  sim::Body body = make_quadcopter(fmt::format("quadcopter-{}", i), std::make_shared<FlightPath>(*flight), t_end);
  body.appear = a.start;
  b.world.add_body(std::move(body));
}

}  // namespace storm::scenarios
