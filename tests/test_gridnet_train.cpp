// GridNet's training-only sample transforms (storm train --thin-movers, --shift-grid): what each
// does to a window of scans and its target, on hand-made scans.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "models/bev.hpp"
#include "models/dataset.hpp"
#include "models/train.hpp"

using namespace storm;
using Eigen::Vector2d;
using Eigen::Vector3d;

TEST_CASE("thinned movers: each actor keeps 5-40 % of its returns in every scan, the rest stays",
          "[gridnet][train]") {
  // Three scans of 200 static points and two actors of 1,000 returns each, the last scan 1 m along x.
  std::vector<models::ScanInput> window(3);
  std::vector<std::vector<uint32_t>> labels(3);
  for (size_t w = 0; w < 3; ++w) {
    window[w].T_world_sensor.translation() = Vector3d(w == 2 ? 1.0 : 0.0, 0, 0);
    for (int i = 0; i < 2200; ++i) {
      window[w].points.push_back({0.001f * static_cast<float>(i), 2.f, 1.f, 50.f});
      labels[w].push_back(i < 200 ? 9u : (251u | (i < 1200 ? 1u : 2u) << 16));
    }
  }
  const auto original = window;
  std::mt19937_64 rng(5);
  const auto last = models::thin_actor_returns(window, labels, rng);
  std::vector<std::array<size_t, 2>> kept(3, {0, 0});
  for (size_t w = 0; w < 3; ++w) {
    size_t statics = 0;
    for (const auto& p : window[w].points) {
      const auto i = static_cast<size_t>(std::lround(p[0] / 0.001f));  // the point's index in the scan
      if (i < 200) ++statics;
      else ++kept[w][i < 1200 ? 0 : 1];
    }
    CHECK(statics == 200);  // static points all stay, in order
    CHECK(window[w].points.front() == original[w].points.front());
    for (size_t a = 0; a < 2; ++a) {
      CHECK(double(kept[w][a]) >= 0.8 * models::kThinKeepMin * 1000);
      CHECK(double(kept[w][a]) <= 1.2 * models::kThinKeepMax * 1000);
    }
  }
  for (size_t a = 0; a < 2; ++a)  // one share per actor, drawn once for the whole window
    CHECK(std::abs(double(kept[0][a]) - double(kept[2][a])) < 0.08 * 1000);
  // The last scan's kept actor returns, in the world: its pose's 1 m along x.
  REQUIRE(last.size() == kept[2][0] + kept[2][1]);
  for (const auto& p : last) CHECK(p.x() >= 1.2 - 1e-6);
  // The same draw from the same seed.
  auto again = original;
  std::mt19937_64 rng2(5);
  CHECK(models::thin_actor_returns(again, labels, rng2).size() == last.size());
  CHECK(again[1].points == window[1].points);
}

TEST_CASE("shifted grids: a sample's pillars and its target move together by whole cells", "[gridnet][train]") {
  models::BevConfig c;  // 0.2 m, 112 cells
  std::vector<models::ScanInput> window(3);
  for (auto& s : window) {
    s.T_world_sensor.translation() = Vector3d(1.0, 2.0, 0.5);
    s.points = {{0.05f, 0.05f, 0.5f, 100.f}, {3.1f, -1.3f, 0.2f, 80.f}, {-10.9f, 0.1f, 0.0f, 60.f}};
  }
  const Vector2d center = models::grid_center(c, window[2].T_world_sensor.translation());
  std::vector<Vector3d> returns;
  for (const auto& p : window[2].points) returns.push_back(window[2].T_world_sensor * Vector3d(p[0], p[1], p[2]));
  const auto target = models::visible_target_grid(c, center, window[2].T_world_sensor.translation(), returns);
  // 3 cells along x, -2 along y: the grid's centre 0.6 m right of the sensor and 0.4 m below it.
  const int dx = 3, dy = -2;
  const Vector2d shift(dx * c.resolution, dy * c.resolution);
  const auto moved = models::shift_target(target, c.cells, dx, dy);
  // The shifted target is the one drawn in the shifted grid, cell for cell; the point 10.9 m left
  // of the sensor (world x -9.9) leaves it, 11.5 m from the new centre.
  CHECK(moved == models::visible_target_grid(c, center + shift, window[2].T_world_sensor.translation(), returns));
  CHECK(std::count(target.begin(), target.end(), 1) == 3);
  CHECK(std::count(moved.begin(), moved.end(), 1) == 2);
  // The sample's pillars sit on the shifted target's cells, their x, y features 0.6 / -0.4 m off.
  std::vector<models::Pillars> plain, shifted;
  std::vector<Vector3d> vel;
  models::make_sample(c, window, 2, 3, plain, vel);
  models::make_sample(c, window, 2, 3, shifted, vel, true, 1, shift);
  REQUIRE(shifted.size() == 3);
  for (const auto& p : shifted) {
    REQUIRE(p.pillars == 2);
    for (const auto cell : p.cells) CHECK(moved[static_cast<size_t>(cell)] == 1);
  }
  const size_t N = static_cast<size_t>(c.max_points);
  const auto f = [&](const models::Pillars& p, int feature, size_t pillar) {
    return p.features[static_cast<size_t>(feature) * N * static_cast<size_t>(p.pillars) + pillar];
  };
  // In ascending cell order the plain grid's pillars are the point at [3.1, -1.3], the far one and
  // the near one; the shifted grid keeps the first and the last.
  REQUIRE(plain[2].pillars == 3);
  const std::pair<size_t, size_t> same[] = {{0, 0}, {1, 2}};  // (shifted, plain)
  for (const auto& [a, b] : same) {
    CHECK(f(shifted[2], 0, a) == Approx(f(plain[2], 0, b) - 0.1 * shift.x()));
    CHECK(f(shifted[2], 1, a) == Approx(f(plain[2], 1, b) - 0.1 * shift.y()));
    CHECK(f(shifted[2], 7, a) == Approx(f(plain[2], 7, b)));  // the offset in its cell stays
  }
  // No shift is the identity, and a shift past the grid leaves nothing.
  CHECK(models::shift_target(target, c.cells, 0, 0) == target);
  const auto gone = models::shift_target(target, c.cells, c.cells, 0);
  CHECK(std::count(gone.begin(), gone.end(), 1) == 0);
}
