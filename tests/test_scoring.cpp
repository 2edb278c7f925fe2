// Scoring: greedy one-to-one matching within DistThresh, and the metrics.
#include <catch2/catch.hpp>

#include "harness/scoring.hpp"

using namespace storm;
using Eigen::Vector3d;

TEST_CASE("scoring: one-to-one greedy matching in ascending distance", "[scoring]") {
  const std::vector<Vector3d> truth = {Vector3d(0, 0, 1), Vector3d(1, 0, 1)};
  // Detection 0 is 0.1 from truth 0 and 0.9 from truth 1; detection 1 is 0.3 from truth 0, 0.5 from truth 1.
  const std::vector<Vector3d> dets = {Vector3d(0.1, 0, 1), Vector3d(0.3, 0, 1), Vector3d(5, 5, 1)};
  auto c = harness::match_frame(truth, dets, 0.75);
  CHECK(c.tp == 2);
  CHECK(c.fp == 1);
  CHECK(c.fn == 0);
  CHECK(c.err_sum == Approx(0.1 + 0.7));
  c = harness::match_frame(truth, dets, 0.5);  // truth 1 now has no detection within 0.5 but d1 at 0.7
  CHECK(c.tp == 1);
  CHECK(c.fp == 2);
  CHECK(c.fn == 1);
  const auto m = harness::metrics(c);
  CHECK(m.precision == Approx(1.0 / 3));
  CHECK(m.recall == Approx(0.5));
  CHECK(m.f1 == Approx(2 * (1.0 / 3) * 0.5 / (1.0 / 3 + 0.5)));
  CHECK(m.pos_err == Approx(0.1));
  const auto empty = harness::metrics({});
  CHECK(empty.precision == 0);
  CHECK(empty.f1 == 0);
}
