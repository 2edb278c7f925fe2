// STORM's temporal-occupancy MOS on scans of tiny analytic scenes rendered by sim/.
#include <catch2/catch.hpp>

#include "detector/motion_segmenter.hpp"
#include "harness/frame_from_scan.hpp"
#include "sim/builtin_scenes.hpp"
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
  CHECK(double(c.moving_dynamic) > 0.7 * double(c.moving));
  CHECK(double(c.static_dynamic) < 0.002 * double(c.static_points));
}

TEST_CASE("MOS: a hovering sensor's own motion is compensated", "[mos]") {
  auto scene = test::make_room_scene(sim::Vec3(8, 8, 3), sim::Vec3::Zero());
  scene.rig.platform =
      std::make_shared<sim::HoverTrajectory>(sim::make_pose(sim::Vec3(0, 0, 1.0)), 0.1, 0.0, 10.0);
  const Counts c = run(scene.world, scene.rig, 40, 15);
  INFO(c.static_dynamic << " of " << c.static_points << " static points called dynamic");
  CHECK(c.static_dynamic <= c.static_points / 500);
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
