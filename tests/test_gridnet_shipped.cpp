// The shipped GridNet on a rendered scene, alone and inside the full storm detector.
#include <catch2/catch.hpp>

#include <filesystem>

#include "detector/detector.hpp"
#include "harness/frame_from_scan.hpp"
#include "models/bev.hpp"
#include "models/gridnet.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "gridnet_helpers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

const std::string kModel = std::string(STORM_SOURCE_DIR) + "/models/gridnet.pt";

}  // namespace

TEST_CASE("the shipped GridNet sees a person walking through a room", "[gridnet][shipped]") {
  REQUIRE(std::filesystem::exists(kModel));
  models::set_torch_threads(1);
  auto net = models::GridNet::load(kModel);
  CHECK(net.config().bev.cells == 112);
  CHECK(net.config().history == 3);
  auto built = scenarios::build_scenario(
      scenarios::load_scenario(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml"), 11);
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  size_t frames = 0, overlap = 0, dynamic_cells = 0, cells_total = 0;
  for (uint64_t k = 0; k < 60; ++k) {
    const sim::Scan scan = simulator.scan(k);
    Vector2d center;
    const auto prob = net.infer(detector::gridnet_input(harness::frame_from_scan(scan)), center);
    if (prob.empty() || k < 20) continue;
    ++frames;
    size_t on = 0;
    for (float p : prob) on += p >= 0.5f;
    dynamic_cells += on;
    cells_total += prob.size();
    for (const auto& t : scan.truth) {  // a dynamic cell within the person's footprint (grown a cell)
      bool hit = false;
      for (size_t cell = 0; cell < prob.size() && !hit; ++cell) {
        if (prob[cell] < 0.5f) continue;
        const Vector2d cc = models::cell_center(net.config().bev, center, static_cast<int64_t>(cell));
        hit = cc.x() >= t.box.min.x() - 0.2 && cc.x() <= t.box.max.x() + 0.2 &&
              cc.y() >= t.box.min.y() - 0.2 && cc.y() <= t.box.max.y() + 0.2;
      }
      overlap += hit;
    }
  }
  INFO("frames " << frames << ", with a dynamic cell on the person " << overlap << ", dynamic share "
                 << double(dynamic_cells) / double(cells_total));
  CHECK(double(overlap) >= 0.8 * double(frames));             // the person is seen
  CHECK(double(dynamic_cells) < 0.01 * double(cells_total));  // and the room is not
}

TEST_CASE("storm, the full detector, tracks a walker with the shipped model and reports GridNet's time",
          "[gridnet][shipped][storm]") {
  auto built = scenarios::build_scenario(
      scenarios::load_scenario(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml"));
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  auto storm = detector::make_detector("storm");
  REQUIRE(storm->name() == "storm");
  size_t found = 0, scored = 0;
  double grid_ms = 0;
  for (uint64_t k = 0; k < 60; ++k) {
    const sim::Scan scan = simulator.scan(k);
    const auto tracks = storm->process(harness::frame_from_scan(scan));
    grid_ms += storm->last_times().gridnet;
    if (scan.stamp < 2.0) continue;
    for (const auto& t : scan.truth) {
      ++scored;
      for (const auto& tr : tracks) found += (tr.position - t.center).norm() <= 0.5;
    }
  }
  CHECK(double(found) >= 0.85 * double(scored));
  CHECK(grid_ms > 0);  // GridNet ran, in its thread, every frame
}
