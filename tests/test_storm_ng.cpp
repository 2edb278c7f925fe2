// STORM NG end to end on rendered scenes: the moving box is detected and tracked, the room is not.
#include <catch2/catch.hpp>

#include "detector/detector.hpp"
#include "harness/frame_from_scan.hpp"
#include "harness/scoring.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/builtin_scenes.hpp"

using namespace storm;

namespace {
harness::Metrics run(sim::World& world, const sim::SensorRig& rig, const sim::SimulatorConfig& cfg,
                     uint64_t frames, double burn_in, double dist, const std::string& name = "storm-ng") {
  sim::Simulator simulator(world, rig, cfg);
  auto detector = detector::make_detector(name);
  auto& det = *detector;
  REQUIRE(det.name() == name);
  harness::Counts counts;
  for (uint64_t k = 0; k < frames; ++k) {
    const sim::Scan scan = simulator.scan(k);
    const auto tracks = det.process(harness::frame_from_scan(scan));
    if (scan.stamp < burn_in) continue;
    std::vector<Eigen::Vector3d> truth, dets;
    for (const auto& t : scan.truth) truth.push_back(t.center);
    for (const auto& t : tracks) dets.push_back(t.position);
    counts += harness::match_frame(truth, dets, dist);
  }
  return harness::metrics(counts);
}
}  // namespace

TEST_CASE("STORM NG: the demo's moving box is tracked after burn-in", "[storm-ng]") {
  auto scene = sim::make_demo_scene(8.0);
  const auto m = run(scene.world, scene.rig, sim::SimulatorConfig{}, 75, 2.0, 0.5);
  INFO("precision " << m.precision << " recall " << m.recall << " pos_err " << m.pos_err << " tp " << m.tp
                    << " fp " << m.fp << " fn " << m.fn);
  CHECK(m.recall > 0.9);
  CHECK(m.precision > 0.9);
  CHECK(m.pos_err < 0.3);  // the centroid of the visible faces lies up to half the 0.5 m box from its centre
}

TEST_CASE("STORM NG: a person walking among 4 obstacles", "[storm-ng]") {
  auto built = scenarios::build_scenario(
      scenarios::load_scenario(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml"));
  const auto m = run(built.world, built.rig, built.sim_config, built.frames(), built.spec.burn_in, 0.5);
  INFO("precision " << m.precision << " recall " << m.recall << " pos_err " << m.pos_err << " tp " << m.tp
                    << " fp " << m.fp << " fn " << m.fn);
  CHECK(m.recall > 0.85);  // measured 0.95 (paper, STORM NG at 4 obstacles: 0.91)
  CHECK(m.precision > 0.95);
  CHECK(m.pos_err < 0.2);
}

TEST_CASE("the baselines: Dynablox and LV-DOT find the demo's box too", "[storm-ng][baselines]") {
  for (const char* name : {"dynablox", "lvdot-nc"}) {
    auto scene = sim::make_demo_scene(8.0);
    const auto m = run(scene.world, scene.rig, sim::SimulatorConfig{}, 75, 2.0, 0.5, name);
    INFO(name << ": precision " << m.precision << " recall " << m.recall);
    if (std::string(name) == "dynablox") {
      CHECK(m.recall > 0.9);
      CHECK(m.precision > 0.9);
    } else {
      // The original LV-DOT (its LiDAR path here: these frames carry no camera) loses the box
      // while it passes the table and keeps wall fragments its random thinning makes jitter
      // (measured: recall 0.51, precision 0.74; lvdot-lidar is the original's detections bit for
      // bit, tests/test_lab_worlds.cpp).
      CHECK(m.recall > 0.4);
      CHECK(m.precision > 0.6);
    }
  }
  detector::DetectorConfig no_model = detector::default_config("storm");
  no_model.gridnet.model = "/nonexistent/gridnet.pt";
  CHECK_THROWS_WITH(detector::make_detector("storm", no_model), Catch::Contains("needs GridNet"));
  CHECK_THROWS_WITH(detector::make_detector("yolo"),
                    Catch::Contains("allowed storm, storm-ng, dynablox, lvdot-nc"));
}

TEST_CASE("STORM NG: a person walking through an empty room, recall >= 0.95 at 0.5 m", "[storm-ng]") {
  auto built = scenarios::build_scenario(
      scenarios::parse_scenario("name: walk\nseed: 4\nduration: 20\nburn_in: 2\n"
                                "actors:\n  - {kind: human, path: {type: waypoints, points: [[-4, 2], [4, "
                                "2], [4, -2], [-4, -2]], loop: true}}\n",
                                "walk.yaml"));
  const auto m = run(built.world, built.rig, built.sim_config, built.frames(), built.spec.burn_in, 0.5);
  INFO("precision " << m.precision << " recall " << m.recall << " pos_err " << m.pos_err);
  CHECK(m.recall >= 0.95);
  CHECK(m.precision >= 0.95);
}
