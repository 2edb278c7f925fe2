// Scenario files, procedural worlds, people, quadcopters and their ground truth.
#include <catch2/catch.hpp>

#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "scenarios/builder.hpp"
#include "scenarios/free_space.hpp"
#include "scenarios/human.hpp"
#include "scenarios/loader.hpp"
#include "scenarios/quadcopter.hpp"
#include "sim/simulator.hpp"

using namespace storm;
using scenarios::ScenarioError;
namespace fs = std::filesystem;

namespace {
const fs::path kScenarios = fs::path(STORM_SOURCE_DIR) / "scenarios";

scenarios::ScenarioSpec parse(const std::string& yaml) {
  return scenarios::parse_scenario(yaml, "test.yaml");
}

// Does the body's geometry at time t enter any obstacle's solid volume? `worst` tracks the
// closest approach of any vertex to an obstacle's footprint (below the obstacle's top).
bool body_hits_obstacle(const sim::Body& body, const std::vector<scenarios::Obstacle>& obstacles, double t,
                        double& worst) {
  for (const auto& part : body.parts) {
    const sim::Pose T = part.trajectory->pose(t);
    for (const auto& v : part.mesh.vertices) {
      const sim::Vec3 w = T * v.cast<double>();
      for (const auto& o : obstacles) {
        if (w.z() > o.height) continue;
        worst = std::min(worst, sim::distance(o.footprint, sim::Vec2(w.x(), w.y())));
        for (const auto& solid : o.solids)
          if (solid.contains(w)) {
            UNSCOPED_INFO("part " << part.name << " vertex " << w.transpose() << " in " << o.name);
            return true;
          }
      }
    }
  }
  return false;
}
}  // namespace

TEST_CASE("every file under scenarios/ loads and builds", "[scenarios]") {
  size_t files = 0, suites = 0;
  for (const auto& e : fs::recursive_directory_iterator(kScenarios)) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    ++files;
    if (scenarios::is_suite_file(e.path().string())) {
      const auto suite = scenarios::load_suite(e.path().string());
      CHECK_FALSE(suite.jobs.empty());
      for (const auto& job : suite.jobs) CHECK(fs::exists(job.scenario_path));
      ++suites;
    } else {
      const auto built = scenarios::build_scenario(scenarios::load_scenario(e.path().string()));
      CHECK(built.frames() > 0);
      CHECK(built.world.bodies().size() == built.spec.actors.size());
    }
  }
  CHECK(files >= 54);   // paper, reference, stress, ci, platform, training
  CHECK(suites == 8);   // camera, ci, faults, fidelity, gridnet, paper, platform, validation
}

TEST_CASE("procedural placement: deterministic per seed, overlap-free, for every count up to 31",
          "[scenarios]") {
  for (int count = 0; count <= 31; ++count) {
    auto spec =
        parse(fmt::format("name: p\nseed: 7\nobstacles:\n  random: {{count: {}, min_gap: 0.3}}\n", count));
    const auto a = scenarios::place_obstacles(spec), b = scenarios::place_obstacles(spec);
    INFO("count " << count);
    REQUIRE(a.size() == static_cast<size_t>(count));
    for (size_t i = 0; i < a.size(); ++i) {
      CHECK((a[i].footprint.center - b[i].footprint.center).norm() == 0.0);
      CHECK(a[i].footprint.yaw == b[i].footprint.yaw);
      CHECK(sim::inside_room(a[i].footprint, 10, 10));
      CHECK(sim::distance(a[i].footprint, sim::Vec2(0, 0)) >= 1.0);  // keep_clear around the sensor
      for (size_t j = 0; j < i; ++j) CHECK(sim::distance(a[i].footprint, a[j].footprint) >= 0.3 - 1e-9);
    }
  }
  // Another seed, another layout.
  auto s1 = parse("name: p\nseed: 1\nobstacles: {random: {count: 10}}\n");
  auto s2 = parse("name: p\nseed: 2\nobstacles: {random: {count: 10}}\n");
  CHECK((scenarios::place_obstacles(s1)[0].footprint.center -
         scenarios::place_obstacles(s2)[0].footprint.center)
            .norm() > 0);
}

TEST_CASE("people never walk into obstacles, and do walk close to them", "[scenarios][human]") {
  const auto built =
      scenarios::build_scenario(scenarios::load_scenario((kScenarios / "paper/humans_31.yaml").string()));
  REQUIRE(built.world.bodies().size() == 3);
  for (uint32_t id = 1; id <= 3; ++id) {
    const sim::Body& body = built.world.body(id);
    double closest = 1e9, travelled = 0;
    sim::Vec3 last = body.parts[0].trajectory->pose(std::max(0.0, body.appear)).translation();
    for (double t = std::max(0.0, body.appear); t <= built.spec.duration; t += 0.2) {
      INFO(body.name << " at t = " << t);
      REQUIRE_FALSE(body_hits_obstacle(body, built.obstacles, t, closest));
      const sim::Vec3 p = body.parts[0].trajectory->pose(t).translation();
      travelled += (p - last).head<2>().norm();
      last = p;
    }
    INFO(body.name);
    CHECK(closest < 0.3);  // some part of the body passes within 0.3 m of an obstacle
    // it keeps walking: at least at the slowest speed squeeze allows it (in the tightest places)
    const auto& a = built.spec.actors[id - 1];
    CHECK(travelled > 0.8 * a.speed * a.squeeze_speed * (built.spec.duration - 6.0));
    CHECK(travelled > 6.0);
  }
}

TEST_CASE("a quadcopter's speed peaks within 5 % of max_speed, accelerations within max_accel",
          "[scenarios][quad]") {
  for (const char* file : {"paper/quad_00.yaml", "paper/quad_26.yaml", "stress/quad_fast_empty.yaml"}) {
    const auto built = scenarios::build_scenario(scenarios::load_scenario((kScenarios / file).string()));
    const auto& a = built.spec.actors.at(0);
    const sim::Trajectory& tr = *built.world.body(1).parts[0].trajectory;
    double peak = 0, peak_acc = 0;
    const double h = 0.05;
    for (double t = h; t + h <= built.spec.duration; t += 0.01) {
      const sim::Vec3 p0 = tr.pose(t - h).translation(), p1 = tr.pose(t).translation(),
                      p2 = tr.pose(t + h).translation();
      peak = std::max(peak, (p2 - p0).norm() / (2 * h));
      peak_acc = std::max(peak_acc, (p2 - 2 * p1 + p0).norm() / (h * h));
      REQUIRE(p1.z() >= a.altitude[0] - 0.1);
      REQUIRE(p1.z() <= a.altitude[1] + 0.1);
    }
    INFO(file);
    CHECK(peak >= 0.95 * a.max_speed);
    CHECK(peak <= 1.05 * a.max_speed);
    CHECK(peak_acc <= 1.1 * a.max_accel);
  }
}

TEST_CASE("ground truth: centre is the box centre, visibility the labelled returns, proximity to obstacles",
          "[scenarios][truth]") {
  const auto spec = scenarios::load_scenario((kScenarios / "stress/human_brushing_pillars.yaml").string());
  auto built = scenarios::build_scenario(spec);
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  double closest = 1e9;
  for (uint64_t k = 0; k < 150; k += 3) {
    const sim::Scan scan = simulator.scan(k);
    REQUIRE(scan.truth.size() == 1);
    const auto& t = scan.truth[0];
    CHECK((t.center - t.box.center()).norm() < 1e-12);
    CHECK((t.box.center() - built.world.body_bounds(t.id, scan.stamp).center()).norm() < 1e-12);
    uint32_t labelled = 0;
    for (const auto& p : scan.points) labelled += p.label == t.id;
    CHECK(t.returns == labelled);
    closest = std::min(closest, t.proximity);
  }
  CHECK(closest < 0.3);  // the walk brushes the pillars
  CHECK(closest > 0.0);  // without touching them
}

TEST_CASE("an actor that starts later is absent before its start", "[scenarios][truth]") {
  auto built =
      scenarios::build_scenario(parse("name: late\nduration: 3\nactors:\n  - {kind: box, speed: 1.0, start: "
                                      "1.0, path: {type: waypoints, points: [[-2, 2], [2, 2]]}}\n"));
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  CHECK_NOTHROW(simulator.check_covers(built.frames()));  // its trajectory starts at its start
  const auto early = simulator.scan(5), late = simulator.scan(15);
  CHECK(early.truth.empty());
  for (const auto& p : early.points) REQUIRE(p.label == 0);
  REQUIRE(late.truth.size() == 1);
  CHECK(late.truth[0].returns > 0);
}

TEST_CASE("bad scenario files: clear errors with file:line and what is allowed", "[scenarios][errors]") {
  auto fails = [](const std::string& yaml, const std::string& needle) {
    INFO(yaml);
    CHECK_THROWS_WITH(scenarios::build_scenario(parse(yaml)), Catch::Contains(needle));
  };
  fails("name: a\nactors:\n  - kind: human\n    speeed: 1.2\n",
        "test.yaml:4: unknown key 'speeed' in actors[0] (did you mean 'speed'?); allowed: kind, height");
  fails("name: a\ndurration: 5\n",
        "test.yaml:2: unknown key 'durration' in the scenario (did you mean 'duration'?)");
  fails("name: a\nactors:\n  - {kind: human, speed: fast}\n",
        "test.yaml:3: actors[0].speed = 'fast': expected a number");
  fails("name: a\nactors:\n  - {kind: human, speed: 3.5}\n", "actors[0].speed = 3.5: allowed  0.5 .. 2 m/s");
  fails("name: a\nroom:\n  size: [10, -2, 3]\n", "test.yaml:3: room.size[1] = -2: allowed  1 .. 100 m");
  fails("name: a\nobstacles:\n  fixed:\n    - {kind: table, at: [4.8, 0]}\n",
        "test.yaml:4: obstacles.fixed[0]: a table at [4.8, 0] does not fit inside the 10 x 10 m room");
  fails("name: a\nobstacles:\n  random: {count: 150}\n", "test.yaml:3: obstacles.random.count = 150: only");
  fails("name: a\nobstacles:\n  fixed:\n    - {kind: rock, at: [1, 1]}\n",
        "obstacles.fixed[0].kind = 'rock': allowed table, pillar, panel, box");
  fails("name: Bad Name\n", "name = 'Bad Name': allowed lower-case letters");
  fails("description: x\n", "test.yaml:1: name is required");
  fails("name: a\nactors:\n  - {kind: quadcopter, max_speed: 9}\n",
        "actors[0].max_speed = 9: allowed  0.5 .. 6 m/s");
  // A waypoint inside an obstacle, and one walled in by panels.
  fails(
      "name: a\nobstacles:\n  fixed:\n    - {kind: box, at: [3, 3], size: [1, 1, 1]}\nactors:\n"
      "  - kind: human\n    path:\n      type: waypoints\n      points: [[-3, -3], [3, 3]]\n",
      "test.yaml:9: actors[0] (human).path.points[1] [3.00, 3.00] is not free");
  fails(
      "name: a\nobstacles:\n  fixed:\n"
      "    - {kind: box, at: [3.0, 1.6], size: [2.4, 0.2, 1.0]}\n    - {kind: box, at: [3.0, 4.4], size: "
      "[2.4, 0.2, 1.0]}\n"
      "    - {kind: box, at: [1.6, 3.0], size: [0.2, 2.4, 1.0]}\n    - {kind: box, at: [4.4, 3.0], size: "
      "[0.2, 2.4, 1.0]}\n"
      "actors:\n  - kind: human\n    path: {type: waypoints, points: [[-3, -3], [3, 3]]}\n",
      "cannot be reached from [-3.00, -3.00] without passing through an obstacle");
  // Flight plans and estimated odometry (sim/README.md, "Platforms", "Odometry").
  fails("name: a\nsensor:\n  motion: {type: flight, heading: sideways}\n",
        "sensor.motion.heading = 'sideways': allowed fixed, path, spin");
  fails("name: a\nsensor:\n  motion: {type: flight, heading: path, yaw_rate: 0}\n",
        "sensor.motion.yaw_rate must be above 0 for heading: path");
  fails("name: a\nsensor:\n  motion: {type: flight, points: [[2, 0, 0.5]]}\n",
        "sensor.motion.points[0] [2, 0, 0.5] is 2.00 m from sensor.mount.at: a flight stays within sensor.keep_out");
  fails("name: a\nobstacles:\n  fixed:\n    - {kind: box, at: [0.5, 0], size: [0.2, 2, 2]}\nsensor:\n"
        "  keep_out: 1.0\n  motion: {type: flight, points: [[0.9, 0, 0.5]]}\n",
        "the leg to sensor.motion.points[0], at [");
  fails("name: a\nsensor:\n  motion: {type: flight, amplitude: 0.05}\n",
        "unknown key 'amplitude' in sensor.motion (flight)");
  fails("name: a\nsensor:\n  odometry_noise: {drift: 0.01}\n",
        "sensor.odometry_noise.drift needs model: estimated");
  fails("name: a\nsensor:\n  odometry_noise: {model: kalman}\n",
        "sensor.odometry_noise.model = 'kalman': allowed exact, estimated");
  {
    const auto spec = parse(
        "name: a\nsensor:\n  keep_out: 1.0\n  motion: {type: flight, points: [[0.8, 0, 0.5], [0.8, 0.8, 0.7]], "
        "loop: true, speed: 1.0, max_accel: 2.0, heading: path, yaw_rate: 45, hover: 0.03}\n"
        "  odometry_noise: {model: estimated, drift: 0.01}\n");
    CHECK(spec.sensor.motion == "flight");
    CHECK(spec.sensor.heading == "path");
    CHECK(spec.sensor.yaw_rate_deg == 45.0);
    CHECK(spec.sensor.odometry == "estimated");
    CHECK(spec.sensor.drift == 0.01);
    CHECK(spec.sensor.latency == 0.02);  // the default
    const auto built = scenarios::build_scenario(spec);
    CHECK(built.sim_config.odometry.estimated);
    // The plan starts at the mount and comes round.
    CHECK((built.rig.pose(0).translation() - sim::Vec3(0, 0, 0.5)).norm() < 0.1);
  }
  CHECK_THROWS_WITH(scenarios::parse_scenario("name: a\nroom: [1, 2\n", "broken.yaml"),
                    Catch::Contains("broken.yaml:") && Catch::Contains("YAML syntax error"));
  CHECK_THROWS_WITH(scenarios::load_scenario("/nonexistent/x.yaml"),
                    Catch::Contains("/nonexistent/x.yaml: cannot read"));
}

TEST_CASE("suite files: detectors, metrics and scenario paths are checked", "[scenarios][errors]") {
  const std::string dir = (kScenarios / "suites").string() + "/x.yaml";
  CHECK_NOTHROW(
      scenarios::parse_suite("name: s\njobs:\n  - scenario: ../ci/box_crossing.yaml\n    criteria:\n      - "
                             "{detector: storm, metric: recall, dist: 0.5, min: 0.9}\n",
                             dir));
  CHECK_THROWS_WITH(scenarios::parse_suite("name: s\njobs:\n  - scenario: ../ci/nope.yaml\n", dir),
                    Catch::Contains("x.yaml:3: jobs[0].scenario = '../ci/nope.yaml': no such file"));
  // A path the system refuses (longer than PATH_MAX) is the file's error, not an exception of the
  // file system (found by fuzz_scenario).
  CHECK_THROWS_WITH(scenarios::parse_suite("name: s\njobs:\n  - scenario: ../" + std::string(5000, 'o') + "\n", dir),
                    Catch::Contains(":3: jobs[0].scenario = '../ooo") && Catch::Contains("no such file"));
  CHECK_THROWS_WITH(scenarios::parse_suite("name: s\ndetectors: [storm, yolo]\njobs: []\n", dir),
                    Catch::Contains("detectors[1] = 'yolo': allowed storm, storm-ng, dynablox, lvdot-nc"));
  CHECK_THROWS_WITH(
      scenarios::parse_suite("name: s\njobs:\n  - scenario: ../ci/box_crossing.yaml\n    criteria:\n"
                             "      - {detector: storm, metric: recall, min: 0.9}\n",
                             dir),
      Catch::Contains("x.yaml:5: jobs[0].criteria[0]: metric recall needs dist"));
  // A criterion against another job names a scenario.
  CHECK_THROWS_WITH(
      scenarios::parse_suite("name: s\njobs:\n  - scenario: ../ci/box_crossing.yaml\n    criteria:\n"
                             "      - {detector: storm, metric: recall, dist: 0.5, against: Box Crossing, min: 0}\n",
                             dir),
      Catch::Contains("x.yaml:5: jobs[0].criteria[0].against = 'Box Crossing': a scenario name"));
}

TEST_CASE("a quadcopter 4 m away gives a sparse handful of returns per scan", "[scenarios][quad]") {
  auto built =
      scenarios::build_scenario(parse("name: q\nduration: 2\nburn_in: 0\nactors:\n  - {kind: quadcopter, "
                                      "path: {type: waypoints, points: [[4, 0, 1.0], [4, 0.01, 1.0]]}}\n"));
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  double total = 0;
  for (uint64_t k = 5; k < 15; ++k) total += simulator.scan(k).truth.at(0).returns;
  INFO("mean returns " << total / 10);
  CHECK(total / 10 >= 10);  // measured 14.9: a 0.6 x 0.2 m silhouette of thin parts at ~1 point/deg^2
  CHECK(total / 10 <= 80);
}

TEST_CASE("same scenario and seed, same bytes, another seed, another world", "[scenarios][determinism]") {
  auto run = [](uint64_t seed) {
    auto built = scenarios::build_scenario(
        scenarios::load_scenario((kScenarios / "ci/human_04_short.yaml").string()), seed);
    sim::Simulator simulator(built.world, built.rig, built.sim_config);
    std::string bytes;
    for (uint64_t k = 0; k < 20; k += 4) {
      const auto s = simulator.scan(k);
      for (const auto& p : s.points) bytes.append(reinterpret_cast<const char*>(&p.x), 12);
      bytes += fmt::format("{:.9f}", s.truth.at(0).center.x());
    }
    return bytes;
  };
  CHECK(run(5) == run(5));
  CHECK(run(5) != run(6));
}

TEST_CASE("free space: any two random free points are joined by a free route, as random_free promises",
          "[scenarios][paths]") {
  // A* runs over 5 cm cells and its route starts at the exact point: a diagonal first step from a
  // start near its cell's corner could cut a blocked corner, and plan() found no route between
  // two points of one region (a 0.5 m box on a random path among 16 obstacles, seed 2112, was an
  // error). The route now leaves through its start cell's centre.
  const auto built = scenarios::build_scenario(
      scenarios::load_scenario((kScenarios / "training/train_31_rest.yaml").string()));
  for (const double clearance : {0.26, 0.37}) {
    const scenarios::FreeSpace space(10.0, 10.0, built.obstacles, clearance);
    sim::Rng rng(11, 3);
    int failed = 0;
    for (int k = 0; k < 400; ++k) {
      const auto a = space.random_free(rng), b = space.random_free(rng);
      REQUIRE(a);
      REQUIRE(b);
      const auto route = space.plan(*a, *b);
      if (!route) {
        ++failed;
        continue;
      }
      REQUIRE(route->size() >= 2);
      CHECK((route->front() - *a).norm() == 0.0);
      CHECK((route->back() - *b).norm() == 0.0);
      for (size_t j = 1; j < route->size(); ++j) CHECK(space.segment_free((*route)[j - 1], (*route)[j]));
    }
    INFO("clearance " << clearance);
    CHECK(failed == 0);
  }
}

TEST_CASE("a box on a random path among obstacles: every goal reachable, the box never in an obstacle",
          "[scenarios][box]") {
  auto spec = scenarios::load_scenario((kScenarios / "training/train_16_rest.yaml").string());
  const auto box = parse("name: b\nactors:\n  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, "
                         "goals: 60}}\n")
                       .actors;
  spec.actors.push_back(box.front());  // beside the world's two walkers: actors[2], as it failed
  spec.seed = 2112;
  const auto built = scenarios::build_scenario(spec);
  REQUIRE(built.world.bodies().size() == 3);
  const sim::Body& body = built.world.body(3);
  REQUIRE(body.kind == "box");
  double closest = 1e9, travelled = 0;
  sim::Vec3 last = body.parts[0].trajectory->pose(0.0).translation();
  for (double t = 0; t <= spec.duration; t += 0.05) {
    INFO("t = " << t);
    REQUIRE_FALSE(body_hits_obstacle(body, built.obstacles, t, closest));
    const sim::Vec3 p = body.parts[0].trajectory->pose(t).translation();
    travelled += (p - last).head<2>().norm();
    last = p;
  }
  CHECK(travelled > 0.9 * 3.0 * spec.duration);  // at its speed all along: 60 goals outlast the run
}
