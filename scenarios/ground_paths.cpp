// People and boxes: routes over the free floor (actor_paths.hpp).
#include <optional>
#include <tuple>

#include <fmt/format.h>

#include "scenarios/actor_paths.hpp"
#include "scenarios/human.hpp"
#include "scenarios/loader.hpp"

namespace storm::scenarios {

using sim::Vec3;

namespace {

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

// A person's goals for path.type random (goals + 1 points) or roam (goals until the person has
// walked the whole run: the straight lines between them add up to 1.6 x the distance walked at
// full speed). Each goal is free, reachable from the one before and at least 1.5 m from it; a
// roamer takes, of a few such goals, the least visited (`seen`, shared by the roamers).
std::vector<Vec2> person_goals(const FreeSpace& space, const ActorSpec& a, const std::string& who, sim::Rng& rng,
                               Coverage& seen, double t_end) {
  const bool roam = a.path.type == "roam";
  const double need = 1.6 * a.speed * std::max(0.0, t_end - a.start) + 3.0;
  double planned = 0;
  std::vector<Vec2> points;
  for (int k = 0; roam ? (planned < need && k < 1000) : k <= a.path.goals; ++k) {
    std::optional<Vec2> p;
    std::vector<Vec2> candidates;  // roam: of a few valid goals, the least visited
    for (int attempt = 0;
         attempt < 200 && (roam ? static_cast<int>(candidates.size()) < Coverage::kCandidates : !p); ++attempt) {
      p = space.random_free(rng, 0.1);
      if (p && !points.empty() && (!space.plan(points.back(), *p) || (*p - points.back()).norm() < 1.5)) p.reset();
      if (roam && p) candidates.push_back(*p);
      if (roam && points.empty() && p) break;
    }
    if (roam && !candidates.empty()) {
      p = *std::min_element(candidates.begin(), candidates.end(),
                            [&](const Vec2& x, const Vec2& y) { return seen.visits(x) < seen.visits(y); });
      if (!points.empty()) seen.add_segment(points.back(), *p);
    }
    if (p && !points.empty()) planned += (*p - points.back()).norm();
    if (!p) fail(a.path.origin, fmt::format("{}: no reachable free goal found (the room is too full for a person)", who));
    points.push_back(*p);
  }
  return points;
}

}  // namespace

void add_people(BuiltScenario& b, const std::vector<Obstacle>& keep_out, double t_end) {
  const ScenarioSpec& spec = b.spec;
  const double rx = spec.room.size[0], ry = spec.room.size[1];
  std::vector<size_t> humans;
  std::vector<HumanShape> shapes;
  double max_half = 0;
  for (size_t i = 0; i < spec.actors.size(); ++i) {
    if (spec.actors[i].kind != "human") continue;
    sim::Rng rng(spec.seed, kActorStream + i);
    shapes.push_back({spec.actors[i].height, rng.uniform(0.9, 1.15)});
    max_half = std::max(max_half, human_half_width(shapes.back()));
    humans.push_back(i);
  }
  if (humans.empty()) return;
  const FreeSpace space(rx, ry, keep_out, max_half + 0.08);  // as walking_clearance()
  // Shared by the roaming walkers: each heads for where nobody has been yet, so that people
  // spread over the room rather than walk in a bunch (the lab's people kept their distance).
  Coverage seen(rx, ry);
  std::vector<Walker> walkers;
  for (const size_t i : humans) {
    const ActorSpec& a = spec.actors[i];
    const std::string who = fmt::format("actors[{}] (human)", i);
    sim::Rng rng(spec.seed, kActorStream + 1000 + i);
    std::vector<Vec2> points;
    std::vector<Origin> origins;
    if (a.path.type == "waypoints") {
      std::tie(points, origins) = floor_waypoints(space, a, who);
      if (a.path.loop) {
        points.push_back(points.front());
        origins.push_back(a.path.point_origins.front());
      }
    } else {
      points = person_goals(space, a, who, rng, seen, t_end);
      origins.assign(points.size(), a.path.origin);
    }
    Walker w;
    w.route = plan_route(space, points, origins, who);
    w.loop = a.path.type == "waypoints" && a.path.loop;
    w.speed = a.speed;
    w.half_width = human_half_width(shapes[walkers.size()]);
    w.squeeze_within = a.squeeze_within;
    w.squeeze_speed = a.squeeze_speed;
    w.start = a.start;
    walkers.push_back(std::move(w));
  }
  const auto paths = simulate_walkers(walkers, space, t_end);
  for (size_t h = 0; h < humans.size(); ++h) {
    sim::Body body =
        make_human(fmt::format("human-{}", humans[h]), shapes[h], std::make_shared<WalkPath>(paths[h]), t_end);
    body.appear = paths[h].appear;
    b.world.add_body(std::move(body));
  }
}

void add_box(BuiltScenario& b, size_t i, const std::vector<Obstacle>& keep_out, double t_end) {
  const ScenarioSpec& spec = b.spec;
  const ActorSpec& a = spec.actors[i];
  const std::string who = fmt::format("actors[{}] ({})", i, a.kind);
  sim::Rng rng(spec.seed, kActorStream + 2000 + i);
  const double half = 0.5 * std::hypot(a.size[0], a.size[1]);
  const FreeSpace space(spec.room.size[0], spec.room.size[1], keep_out, half + 0.05);
  std::vector<Vec2> points;
  std::vector<Origin> origins;
  if (a.path.type == "waypoints") {
    std::tie(points, origins) = floor_waypoints(space, a, who);
  } else {
    for (int k = 0; k <= a.path.goals; ++k) {  // any two random_free points reach each other
      const auto p = space.random_free(rng);
      if (!p) fail(a.path.origin, who + ": no free goal found");
      points.push_back(*p);
      origins.push_back(a.path.origin);
    }
  }
  std::vector<Vec2> route = plan_route(space, points, origins, who);
  if (a.path.loop) {
    const auto back = plan_route(space, {route.back(), route.front()}, {origins.front(), origins.front()}, who);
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

}  // namespace storm::scenarios
