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

TEST_CASE("scoring: two truths, three detections, exact metrics, ties broken by index", "[scoring]") {
  // Truth A at the origin, B 2 m away. Detections: d0 0.2 from A, d1 0.4 from B, d2 0.6 from A.
  const std::vector<Vector3d> truth = {Vector3d(0, 0, 0), Vector3d(2, 0, 0)};
  const std::vector<Vector3d> dets = {Vector3d(0.2, 0, 0), Vector3d(2, 0.4, 0), Vector3d(0, 0.6, 0)};
  const auto pairs = harness::match_pairs(truth, dets, 1.0);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0].truth == 0);
  CHECK(pairs[0].detection == 0);
  CHECK(pairs[1].truth == 1);
  CHECK(pairs[1].detection == 1);
  const auto m = harness::metrics(harness::match_frame(truth, dets, 1.0));
  CHECK(m.tp == 2);
  CHECK(m.fp == 1);
  CHECK(m.fn == 0);
  CHECK(m.precision == Approx(2.0 / 3.0));
  CHECK(m.recall == Approx(1.0));
  CHECK(m.f1 == Approx(0.8));
  CHECK(m.pos_err == Approx(0.3));
  // A tie: two detections exactly 0.5 from one truth: the lower index wins, every time.
  const std::vector<Vector3d> one = {Vector3d(0, 0, 0)};
  const std::vector<Vector3d> tied = {Vector3d(0, 0.5, 0), Vector3d(0.5, 0, 0)};
  for (int rep = 0; rep < 3; ++rep) {
    const auto p = harness::match_pairs(one, tied, 1.0);
    REQUIRE(p.size() == 1);
    CHECK(p[0].detection == 0);
  }
  // Matching at a smaller DistThresh keeps exactly the pairs within it (what frames.csv relies on).
  const auto at_half = harness::match_pairs(truth, dets, 0.3);
  REQUIRE(at_half.size() == 1);
  CHECK(at_half[0].detection == 0);
}
