// GridNet's dynamic cells as 2D detections (models/bev.hpp): components and the split at peaks; the
// small-mover weights of the loss, which use the same components.
#include <catch2/catch.hpp>

#include <vector>

#include "models/bev.hpp"

using namespace storm;
using Eigen::Vector2d;

TEST_CASE("2D detections: components, their cells, and the split at probability peaks", "[gridnet][fusion]") {
  models::BevConfig c;  // 0.2 m cells; a grid centred on the origin
  const Vector2d center(0, 0);
  std::vector<float> prob(static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells), 0.f);
  auto at = [&](double x, double y) -> float& {
    return prob[static_cast<size_t>(models::cell_of(c, center, Vector2d(x, y)))];
  };
  // Two people side by side: one 8-connected component of 2 x 4 cells (x 0.1 .. 0.7, y 0.1 .. 0.3),
  // peaks 0.95 at x = 0.1 and x = 0.7 (0.6 m apart), 0.7 between them.
  for (const double x : {0.1, 0.3, 0.5, 0.7})
    for (const double y : {0.1, 0.3}) at(x, y) = (x < 0.2 || x > 0.6) ? 0.95f : 0.7f;
  at(-3.1, -3.1) = 0.9f;  // a lone cell elsewhere: under min_cells
  std::vector<int> comp;
  const auto blobs = models::dynamic_cells_to_detections(c, center, prob, 0.6f, 2, &comp);
  REQUIRE(blobs.size() == 1);
  CHECK(blobs[0].x() == Approx(0.4).margin(1e-9));  // symmetric weights
  CHECK(comp[static_cast<size_t>(models::cell_of(c, center, Vector2d(0.5, 0.3)))] == 0);
  CHECK(comp[static_cast<size_t>(models::cell_of(c, center, Vector2d(-3.1, -3.1)))] == -1);
  // Split at peaks 0.5 m apart: two detections, each the weighted centroid of its half.
  auto split = comp;
  const auto peaks = models::split_at_peaks(c, center, prob, 0.5, split);
  REQUIRE(peaks.size() == 2);
  const double left = (0.95 * 0.1 + 0.7 * 0.3) / (0.95 + 0.7);
  CHECK(peaks[0].x() == Approx(left).margin(1e-6));  // the first peak in cell order: x = 0.1
  CHECK(peaks[1].x() == Approx(0.8 - left).margin(1e-6));
  CHECK(peaks[0].y() == Approx(0.2).margin(1e-6));
  CHECK(split[static_cast<size_t>(models::cell_of(c, center, Vector2d(0.3, 0.1)))] == 0);
  CHECK(split[static_cast<size_t>(models::cell_of(c, center, Vector2d(0.5, 0.1)))] == 1);
  // With a radius wider than the component, one peak: the component's own centroid.
  auto whole = comp;
  const auto one = models::split_at_peaks(c, center, prob, 0.7, whole);
  REQUIRE(one.size() == 1);
  CHECK(one[0].isApprox(blobs[0], 1e-6));
}

TEST_CASE("small-mover weights: the cells of a mover seen in few cells weigh full / n", "[gridnet]") {
  models::BevConfig c;
  const Vector2d center(0, 0);
  std::vector<uint8_t> t(static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells), 0);
  auto cell = [&](double x, double y) { return static_cast<size_t>(models::cell_of(c, center, Vector2d(x, y))); };
  for (const double x : {0.1, 0.3, 0.5})  // a fully seen walker: 3 x 2 = 6 cells
    for (const double y : {0.1, 0.3}) t[cell(x, y)] = 1;
  t[cell(-2.1, 1.1)] = 1;  // one seen in 2 diagonal cells (one 8-connected component)
  t[cell(-1.9, 1.3)] = 1;
  t[cell(3.1, -3.1)] = 1;  // one seen in a single cell
  const auto w = models::small_mover_weights(c, t, 6, 4.0);
  CHECK(w[cell(0.3, 0.1)] == 1.f);             // 6 / 6
  CHECK(w[cell(-2.1, 1.1)] == 3.f);            // 6 / 2
  CHECK(w[cell(-1.9, 1.3)] == 3.f);
  CHECK(w[cell(3.1, -3.1)] == 4.f);            // 6 / 1, capped at 4
  CHECK(w[cell(1.1, 1.1)] == 1.f);             // not a target
  CHECK(models::small_mover_weights(c, t, 0, 4.0) == std::vector<float>(t.size(), 1.f));  // off
}
