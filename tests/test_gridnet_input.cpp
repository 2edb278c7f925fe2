// GridNet's input alignment (models/dataset.hpp make_sample, GridNet::infer): the ego-aligned
// history (every scan in the current scan's grid) against the unaligned one (each scan in the grid
// of its own sensor position), in pillarisation, the model file and the cached inference.
#include <catch2/catch.hpp>

#include <utility>
#include <vector>

#include "models/bev.hpp"
#include "models/dataset.hpp"
#include "models/gridnet.hpp"
#include "models/model_file.hpp"
#include "gridnet_helpers.hpp"

using namespace storm;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// n scans of a sensor moving +1 m in x per scan, each seeing one static point at world (3, 1, 1).
std::vector<models::ScanInput> moving_sensor(int n = 3) {
  std::vector<models::ScanInput> scans(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto& s = scans[static_cast<size_t>(k)];
    s.T_world_sensor.translation() = Vector3d(k, 0, 0);
    s.v_body = Vector3d(10, 0, 0);
    s.points.push_back({3.0f - static_cast<float>(k), 1.0f, 1.0f, 100.f});
  }
  return scans;
}

}  // namespace

TEST_CASE("GridNet's input: aligned scans share the current grid, unaligned ones keep their own",
          "[gridnet]") {
  const models::BevConfig c;  // 0.2 m cells
  const auto scans = moving_sensor();
  std::vector<models::Pillars> pil;
  std::vector<Vector3d> vel;
  models::make_sample(c, scans, 2, 3, pil, vel);  // aligned: the static point on one cell in all three
  REQUIRE(pil.size() == 3);
  const int64_t here = models::cell_of(c, Vector2d(2, 0), Vector2d(3, 1));
  for (const auto& p : pil) CHECK(p.cells == std::vector<int64_t>{here});
  models::make_sample(c, scans, 2, 3, pil, vel, false);  // unaligned: 1 m = 5 cells per scan
  CHECK(pil[2].cells == std::vector<int64_t>{here});
  CHECK(pil[1].cells == std::vector<int64_t>{here + 5});
  CHECK(pil[0].cells == std::vector<int64_t>{here + 10});
  // A stride of 2: scans 4, 2 and 0 of five, unaligned: 2 m = 10 cells apart.
  const auto five = moving_sensor(5);
  models::make_sample(c, five, 4, 3, pil, vel, false, 2);
  const int64_t last = models::cell_of(c, Vector2d(4, 0), Vector2d(3, 1));
  CHECK(pil[2].cells == std::vector<int64_t>{last});
  CHECK(pil[1].cells == std::vector<int64_t>{last + 10});
  CHECK(pil[0].cells == std::vector<int64_t>{last + 20});
  models::make_sample(c, five, 1, 3, pil, vel, false, 2);  // before the start: scan 0 repeated
  CHECK(pil[0].cells == pil[1].cells);
}

TEST_CASE("an unaligned GridNet: its model file says so, and cached inference equals a batch", "[gridnet]") {
  models::GridNetConfig cfg = test::tiny_gridnet();
  cfg.width = 8;
  CHECK(models::config_string(cfg).find("aligned") == std::string::npos);  // the default: as before
  cfg.aligned = 0;
  const std::string line = models::config_string(cfg);
  CHECK(line.find(" aligned=0") != std::string::npos);
  CHECK(models::parse_config(line, "m.pt").aligned == 0);
  CHECK_THROWS_WITH(models::parse_config(line + " aligned=2", "m.pt"), Catch::Contains("aligned = 2: allowed 1"));
  cfg.stride = 3;
  CHECK(models::parse_config(models::config_string(cfg), "m.pt").stride == 3);
  CHECK_THROWS_WITH(models::parse_config(line + " stride=0", "m.pt"), Catch::Contains("stride = 0: allowed 1"));
  models::set_torch_threads(1);
  for (const auto& [aligned, stride] : std::vector<std::pair<int, int>>{{1, 1}, {0, 1}, {1, 2}, {0, 2}}) {
    cfg.aligned = aligned;
    cfg.stride = stride;
    models::GridNet net(cfg, 3);
    auto scans = moving_sensor(6);
    for (auto& s : scans) s.T_world_sensor.translation() *= 0.5;  // 0.5 m per scan: one cell of this grid
    Vector2d center;
    std::vector<float> cached;
    for (size_t k = 0; k < scans.size(); ++k) {
      cached = net.infer(scans[k], center);
      CHECK(cached.empty() == (k < static_cast<size_t>(2 * stride)));  // until T scans, stride apart
    }
    CHECK(center.isApprox(Vector2d(2.5, 0)));
    std::vector<models::Pillars> pil;
    std::vector<Vector3d> vel;
    models::make_sample(cfg.bev, scans, 5, 3, pil, vel, aligned == 1, stride);
    const auto batch = net.predict(models::make_batch(cfg.bev, {pil}, {vel}));
    REQUIRE(cached.size() == batch[0].size());
    for (size_t k = 0; k < cached.size(); ++k) CHECK(cached[k] == Approx(batch[0][k]).margin(1e-5));
  }
}
