// STORM's temporal-occupancy MOS on scans of tiny analytic scenes rendered by sim/.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

#include "detector/detector.hpp"
#include "detector/motion_segmenter.hpp"
#include "detector/voxel_walk.hpp"
#include "harness/frame_from_scan.hpp"
#include "sim/builtin_scenes.hpp"
#include "sim/rng.hpp"
#include "sim_helpers.hpp"

using namespace storm;

namespace {
struct Counts {
  size_t moving = 0, moving_dynamic = 0, static_points = 0, static_dynamic = 0;
};
// Runs the segmenter over `frames` scans and counts its decisions against the labels from `first` on.
Counts run(sim::World& world, const sim::SensorRig& rig, uint64_t frames, uint64_t first,
           const detector::MosConfig& cfg = {}) {
  sim::Simulator simulator(world, rig, sim::SimulatorConfig{});
  detector::MotionSegmenter mos(cfg);
  Counts c;
  for (uint64_t k = 0; k < frames; ++k) {
    const sim::Scan scan = simulator.scan(k);
    const auto& r = mos.process(harness::frame_from_scan(scan));
    if (k < first) continue;
    for (size_t i = 0; i < scan.points.size(); ++i) {
      if (!r.used[i]) continue;
      if (scan.points[i].label) {
        ++c.moving;
        c.moving_dynamic += r.dynamic[i];
      } else {
        ++c.static_points;
        c.static_dynamic += r.dynamic[i];
      }
    }
  }
  return c;
}
}  // namespace

TEST_CASE("MOS: a static room stays static", "[mos]") {
  auto scene = test::make_room_scene(sim::Vec3(10, 10, 3), sim::Vec3(0.3, -0.2, 0.5));
  const Counts c = run(scene.world, scene.rig, 40, 15);
  INFO(c.static_dynamic << " of " << c.static_points << " static points called dynamic");
  CHECK(c.static_points > 100000);
  CHECK(c.static_dynamic <= c.static_points / 1000);
}

TEST_CASE("MOS: a box moving through free space is dynamic, the room around it is not", "[mos]") {
  auto scene = sim::make_demo_scene(5.0);
  const Counts c = run(scene.world, scene.rig, 45, 20);  // scored after tau_u + 1 s
  INFO("box: " << c.moving_dynamic << " of " << c.moving << "; static: " << c.static_dynamic << " of "
               << c.static_points);
  CHECK(c.moving > 2000);
  // 0.67 (0.75 before the edge guard): the box's lowest 0.2-0.3 m, 2-4 m from a sensor 0.5 m up,
  // lies where only rays within 3 deg of the field of view's lower edge reach, and those carve no
  // free space (detector/README.md, "Moving platforms": grazing the floor, they cannot be trusted).
  CHECK(double(c.moving_dynamic) > 0.62 * double(c.moving));
  CHECK(double(c.static_dynamic) < 0.002 * double(c.static_points));
  detector::MosConfig no_guard;
  no_guard.edge_guard_deg = 0;
  const Counts all = run(scene.world, scene.rig, 45, 20, no_guard);
  CHECK(double(all.moving_dynamic) > 0.7 * double(all.moving));
}

TEST_CASE("MOS: a box appearing in observed free space is dynamic at once, static tau_o after it parks",
          "[mos]") {
  // The room around the box is observed free from the first scan; the box appears at t = 2 s
  // (after tau_u = 1 s) and stands still. Its voxels were free space: its points are dynamic in
  // the first scan that sees it; once occupied for tau_o = 0.5 s they are static again.
  auto scene = test::make_room_scene({8, 8, 3}, {0, 0, 0.5});
  sim::Body box;
  box.name = "box";
  box.kind = "box";
  box.appear = 2.0;
  box.parts.push_back({"body", sim::make_box({0.5, 0.5, 1.0}),
                       std::make_shared<sim::StaticTrajectory>(sim::make_pose({2.0, 1.0, 0.5}))});
  scene.world.add_body(std::move(box));
  sim::Simulator simulator(scene.world, scene.rig, test::noiseless());
  detector::MosConfig cfg;
  detector::MotionSegmenter mos(cfg);
  std::vector<double> share;  // per frame with the box: its share of dynamic points
  std::vector<double> stamps;
  for (uint64_t k = 0; k < 35; ++k) {
    const sim::Scan scan = simulator.scan(k);
    const auto& r = mos.process(harness::frame_from_scan(scan));
    size_t on = 0, dyn = 0;
    for (size_t i = 0; i < scan.points.size(); ++i)
      if (scan.points[i].label && r.used[i]) ++on, dyn += r.dynamic[i];
    if (on) {
      share.push_back(double(dyn) / double(on));
      stamps.push_back(scan.stamp);
    }
  }
  REQUIRE(!share.empty());
  CHECK(stamps.front() == Approx(2.1).margin(0.06));  // the first scan after it appears
  // Not all of it: the box's lowest visible layer (0.2-0.4 m up, 2 m away) borders the layer
  // below the field of view's edge, which no ray ever observed, so it never turned free
  // (observed_neighbours; 1.0 without that rule).
  CHECK(share.front() > 0.75);                         // dynamic in that very scan
  for (size_t i = 0; i < share.size(); ++i) {
    INFO("t = " << stamps[i] << " s: " << share[i] << " dynamic");
    if (stamps[i] - stamps.front() >= cfg.tau_o + 0.1 + 1e-6) CHECK(share[i] < 0.05);  // parked: static
  }
}

TEST_CASE("MOS: a hovering sensor's own motion is compensated", "[mos]") {
  auto scene = test::make_room_scene(sim::Vec3(8, 8, 3), sim::Vec3::Zero());
  scene.rig.platform =
      std::make_shared<sim::HoverTrajectory>(sim::make_pose(sim::Vec3(0, 0, 1.0)), 0.1, 0.0, 10.0);
  const Counts c = run(scene.world, scene.rig, 40, 15);
  INFO(c.static_dynamic << " of " << c.static_points << " static points called dynamic");
  CHECK(c.static_dynamic <= c.static_points / 500);
}

TEST_CASE("MOS: a static room with a pillar seen from a flying sensor stays static", "[mos][platform]") {
  // A box room with a foam-pillar-sized box, the sensor on a multirotor flying a loop at 1 m/s
  // (2 m/s^2: the airframe tilts up to 11 deg), facing along its path and turning at 30 deg/s.
  // Tilting shows the floor (below the -7 deg edge when level) and moving shows the pillar's
  // faces from new sides: none of it may turn "dynamic". Before the edge guard, the observed-
  // neighbours rule and the occupied streak that survives blocked scans (detector/README.md,
  // "Moving platforms"), thousands of points did.
  auto scene = test::make_room_scene(sim::Vec3(8, 6, 3), sim::Vec3::Zero());
  const sim::Vec3 pillar(0.6, 0.6, 1.4);
  sim::Mesh mesh;
  mesh.append(sim::make_box(pillar), sim::make_pose({2.8, 1.2, 0.7}));
  scene.world.add_obstacle("pillar", mesh, sim::Rect{{2.8, 1.2}, {0.3, 0.3}, 0.0}, 1.4, 0.5f);
  sim::FlightPlan plan;
  plan.points = {{0, 0, 1.0}, {1.5, 0, 1.0}, {1.5, 1.0, 1.2}, {-1.0, 1.0, 1.0}};
  plan.loop = true;
  plan.speed = 1.0;
  plan.max_accel = 2.0;
  plan.heading = sim::FlightPlan::Heading::path;
  plan.yaw_rate = 30 * sim::kDegToRad;
  scene.rig.platform = std::make_shared<sim::FlightPlanTrajectory>(plan, 0.0, 20.0);
  const Counts now = run(scene.world, scene.rig, 150, 30);
  INFO(now.static_dynamic << " of " << now.static_points << " static points called dynamic");
  CHECK(now.static_points > 500000);
  CHECK(now.static_dynamic <= now.static_points / 100000);
  detector::MosConfig before;
  before.observed_neighbours = false;
  before.blocked_keeps_occupied = false;
  before.edge_guard_deg = 0;  // edge_margin then applies to no ray
  const Counts old = run(scene.world, scene.rig, 150, 30, before);
  INFO("before: " << old.static_dynamic);
  CHECK(old.static_dynamic > 100 * std::max<size_t>(1, now.static_dynamic));
}

TEST_CASE("MOS: bad configuration names the field", "[mos][errors]") {
  detector::MosConfig cfg;
  cfg.tau_u = 0;
  CHECK_THROWS_WITH(detector::MotionSegmenter(cfg), Catch::Contains("mos.tau_u = 0"));
  cfg = {};
  cfg.grid.resolution = 5;
  CHECK_THROWS_WITH(detector::MotionSegmenter(cfg),
                    Catch::Contains("grid.resolution = 5: allowed 0.02 .. 2 m"));
}

TEST_CASE("voxel walk: exactly the voxels a fine brute-force sampler finds", "[mos]") {
  detector::GridConfig gc;
  gc.radius = 3.0;
  const detector::OccupancyGrid grid(gc, Eigen::Vector3d::Zero());
  sim::Rng rng(9, 9);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5), rng.uniform(-0.8, 3.5));
    const Eigen::Vector3d b(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5), rng.uniform(-0.8, 3.5));
    std::vector<size_t> walked;
    detector::walk_voxels(grid, a, b, [&](size_t i) { walked.push_back(i); });
    std::vector<size_t> sampled;  // every voxel the segment passes, sampled every 0.1 mm
    const int n = static_cast<int>((b - a).norm() / 1e-4) + 1;
    for (int k = 0; k <= n; ++k) {
      const auto idx = grid.index(a + (b - a) * (double(k) / n));
      if (idx && (sampled.empty() || sampled.back() != *idx)) sampled.push_back(*idx);
    }
    std::vector<size_t> w = walked, s = sampled;
    std::sort(w.begin(), w.end());
    std::sort(s.begin(), s.end());
    // Samples can miss a voxel the segment only grazes (a corner within 0.1 mm): every sampled
    // voxel is walked, in order, and the walk adds at most such grazed ones.
    INFO("trial " << trial);
    REQUIRE(std::includes(w.begin(), w.end(), s.begin(), s.end()));
    REQUIRE(walked.size() <= sampled.size() + 2);
    REQUIRE(walked.front() == sampled.front());
    REQUIRE(walked.back() == sampled.back());
  }
}

TEST_CASE("bad input: NaN points, empty scans, stale stamps, bent poses are survived and counted",
          "[mos][errors]") {
  auto scene = sim::make_demo_scene(6.0);
  sim::Simulator simulator(scene.world, scene.rig, sim::SimulatorConfig{});
  for (const std::string name : {"storm-ng", "dynablox", "lvdot-nc"}) {
    auto det = detector::make_detector(name);
    INFO(name);
    for (uint64_t k = 0; k < 30; ++k) det->process(harness::frame_from_scan(simulator.scan(k)));
    detector::Frame good = harness::frame_from_scan(simulator.scan(30));
    detector::Frame nan = good;
    nan.points[5].x = std::nanf("");
    nan.points[7].z = std::numeric_limits<float>::infinity();
    CHECK_NOTHROW(det->process(nan));
    CHECK(det->warnings().dropped_points == 2);
    detector::Frame stale = good;  // the same stamp again
    CHECK(det->process(stale).empty());
    CHECK(det->warnings().rejected_frames == 1);
    CHECK(det->warnings().last.find("is not after the previous frame") != std::string::npos);
    detector::Frame bent = harness::frame_from_scan(simulator.scan(31));
    bent.T_world_sensor.linear() *= 1.1;
    bent.sensor_poses.poses.clear();
    CHECK(det->process(bent).empty());
    CHECK(det->warnings().rejected_frames == 2);
    detector::Frame endless = harness::frame_from_scan(simulator.scan(31));
    endless.stamp = std::numeric_limits<double>::infinity();  // after every stamp, but not a time
    CHECK(det->process(endless).empty());
    CHECK(det->warnings().rejected_frames == 3);
    CHECK(det->warnings().last.find("frame stamp inf or start") != std::string::npos);
    detector::Frame empty = harness::frame_from_scan(simulator.scan(32));
    empty.points.clear();
    CHECK_NOTHROW(det->process(empty));
    detector::Frame far = harness::frame_from_scan(simulator.scan(33));
    far.points[0] = {500.f, 0.f, 0.f, 10.f, 0.f};  // beyond range: ignored
    CHECK_NOTHROW(det->process(far));
    // The state stayed valid: the box is still found in the next frames (LV-DOT: as often as
    // without the faults, but for the empty scan, which clears its tracks by its own rule, so the
    // box needs its 15 consistent ticks again).
    size_t found = 0;
    for (uint64_t k = 34; k < 45; ++k)
      found += !det->process(harness::frame_from_scan(simulator.scan(k))).empty();
    if (name != "lvdot-nc") {
      CHECK(found >= 9);
    } else {
      auto clean = detector::make_detector(name);
      size_t clean_found = 0;
      for (uint64_t k = 0; k < 45; ++k) {
        detector::Frame f = harness::frame_from_scan(simulator.scan(k));
        if (k == 32) f.points.clear();
        const bool any = !clean->process(f).empty();
        if (k >= 34) clean_found += any;
      }
      INFO("lvdot-nc found the box in " << found << " frames, without the other faults " << clean_found);
      CHECK(found + 1 >= clean_found);
    }
  }
}
