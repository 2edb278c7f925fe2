// Scoring: greedy one-to-one matching within DistThresh, and the metrics.
#include <algorithm>

#include <catch2/catch.hpp>

#include "harness/frame_score.hpp"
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

namespace {
// A person 2 m in front of the sensor: marker at the crown of the head, box centre at the waist.
harness::TruthObject person(uint32_t id, double x, double y, uint32_t returns = 300) {
  harness::TruthObject t;
  t.id = id;
  t.kind = "human";
  t.reference = Vector3d(x, y, 1.72);
  t.center = Vector3d(x, y, 0.88);
  t.box_min = Vector3d(x - 0.25, y - 0.3, 0.0);
  t.box_max = Vector3d(x + 0.25, y + 0.3, 1.76);
  t.returns = returns;
  t.proximity = 3.0;
  return t;
}
storm::detector::Track track(uint32_t id, const Vector3d& p) {
  storm::detector::Track t;
  t.id = id;
  t.position = p;
  t.box_min = p - Vector3d(0.2, 0.2, 0.5);
  t.box_max = p + Vector3d(0.2, 0.2, 0.5);
  return t;
}
harness::FrameTruth frame_of(std::vector<harness::TruthObject> present, double since_start = 10.0) {
  harness::FrameTruth f;
  f.frame = 7;
  f.stamp = 10.0;
  f.since_start = since_start;
  f.present = std::move(present);
  for (size_t i = 0; i < f.present.size(); ++i) f.truth.push_back(i);
  return f;
}
}  // namespace

TEST_CASE("scoring: the paper's way and the strict way differ where a person is split in two",
          "[scoring][paper]") {
  // Legs-and-torso centroid 0.1 m beside the head in the ground plane, 0.72 m below it; a second
  // cluster (an arm) 0.35 m to the side.
  const auto f = frame_of({person(1, 2.0, 0.0)});
  const std::vector<storm::detector::Track> tracks = {track(4, {2.1, 0.0, 1.0}), track(5, {2.0, 0.35, 0.6})};
  harness::DetectorResult r;
  harness::BinMap bins;
  harness::score_frame(f, tracks, r, bins);
  // Paper: found at 0.25 m (0.1 m in the ground plane), neither detection false.
  const auto p = r.at(0.25);
  CHECK(p.tp == 1);
  CHECK(p.fn == 0);
  CHECK(p.fp == 0);
  CHECK(p.hits == 2);
  CHECK(p.precision == 1.0);
  CHECK(p.pos_err == Approx(0.1));
  // Precision does not move with DistThresh; recall does (at 0.05 m the match is too far).
  CHECK(r.at(0.05).precision == 1.0);
  CHECK(r.at(0.05).recall == 0.0);
  // Strict: 3D from the box centre (0.88 m up): 0.16 m; the arm is a false positive.
  const auto s = r.at(0.25, harness::Scoring::strict);
  CHECK(s.tp == 1);
  CHECK(s.fp == 1);
  CHECK(s.precision == Approx(0.5));
  CHECK(s.pos_err == Approx(std::sqrt(0.01 + 0.12 * 0.12)));
  // frames.csv rows: the truth (paper match 4), the arm (belongs to actor 1, not false).
  REQUIRE(r.rows.size() == 2);
  CHECK(r.rows[0].det_id == 4);
  CHECK(r.rows[0].strict_det_id == 4);
  CHECK(r.rows[1].det_id == 5);
  CHECK(r.rows[1].belongs == 1);
  CHECK(r.rows[1].cause.empty());
}

TEST_CASE("scoring: a detection belongs to a mover within 1 m in the ground plane or in its grown box",
          "[scoring][paper]") {
  const std::vector<harness::ActorExtent> actors = {
      {Vector3d(0, 0, 1.7), Vector3d(-0.3, -0.3, 0), Vector3d(0.3, 0.3, 1.8)},
      {Vector3d(5, 0, 1.0), Vector3d(2.0, -0.5, 0), Vector3d(5.5, 0.5, 2.0)}};  // a long box
  CHECK(harness::belongs_to({0.9, 0, 0.2}, actors) == 0);   // 0.9 m, far below the marker: still
  CHECK(harness::belongs_to({1.01, 0, 1.7}, actors) == -1); // just beyond 1 m, outside both boxes
  CHECK(harness::belongs_to({2.9, 0.6, 1.0}, actors) == 1); // 2.1 m from its marker, in its box + 0.25 m
  CHECK(harness::belongs_to({4.5, 0, 1.0}, actors) == 1);   // the nearer marker wins
}

TEST_CASE("scoring: causes of misses and false positives", "[scoring][causes]") {
  harness::DetectorResult r;
  harness::BinMap bins;
  // Nothing detected: one person unseen, one with 5 returns, one with 300 (an 'other' miss).
  harness::score_frame(frame_of({person(1, 2, 0, 0), person(2, -2, 0, 5), person(3, 0, 3, 300)}), {}, r, bins);
  CHECK(r.fn_causes.at("occluded") == 1);
  CHECK(r.fn_causes.at("few_returns") == 1);
  CHECK(r.fn_causes.at("other") == 1);
  // Early in the job every miss is the grid still warming up.
  harness::score_frame(frame_of({person(1, 2, 0, 0)}, 1.0), {}, r, bins);
  CHECK(r.fn_causes.at("not_warm") == 1);
  // Two people 0.6 m apart, one detection between them holding both markers in its box: one is
  // found, the other merged.
  harness::DetectorResult m;
  auto two = frame_of({person(1, 2.0, -0.3), person(2, 2.0, 0.3)});
  auto big = track(9, {2.0, -0.25, 1.0});
  big.box_min.y() = -0.6;
  big.box_max.y() = 0.6;
  harness::score_frame(two, {big}, m, bins);
  CHECK(m.fn_causes.at("merged_mover") == 1);
  // A detection 0.7 m off: displaced. One 1.5 m off: a false positive split from the mover.
  harness::DetectorResult d;
  harness::score_frame(frame_of({person(1, 2, 0)}), {track(3, {2.7, 0, 1.0}), track(4, {2.0, 1.5, 1.0})}, d, bins);
  CHECK(d.fn_causes.at("displaced") == 1);
  CHECK(d.fp_causes.at("split") == 1);
  // Beside a static obstacle, far from any mover: 'static'; where a mover was 1 s ago: 'trail'.
  harness::DetectorResult st;
  std::vector<harness::ObstacleFootprint> obstacles = {{sim::Rect{{-3, 3}, {0.3, 0.3}, 0.0}, 1.0}};
  harness::MarkerHistory history;
  history.add(9.0, {person(1, 3, -3)});
  auto f = frame_of({person(1, 2, 0)});
  f.obstacles = &obstacles;
  f.history = &history;
  harness::score_frame(f, {track(2, {2, 0, 1}), track(5, {-3.2, 3.0, 0.5}), track(6, {3.3, -3.1, 1.0})}, st, bins);
  CHECK(st.fp_causes.at("static") == 1);
  CHECK(st.fp_causes.at("trail") == 1);
  CHECK(st.fn_causes.empty());
}

TEST_CASE("scoring: truth is any actor with part of its box in view, whatever the mount height",
          "[scoring][mount]") {
  // A 1.76 m person 2.5 m from a sensor mounted at 2 m: the box centre (0.88 m up) is 24 deg
  // below the horizon, far under the Mid-360's -7 deg edge; the top of the box, 0.24 m below the
  // sensor, is at 5-6 deg: head and shoulders are in view.
  detector::Pose T = detector::Pose::Identity();
  T.translation() = Vector3d(0, 0, 2.0);
  const harness::RunOptions o;
  const Vector3d lo(2.25, -0.25, 0.0), hi(2.75, 0.25, 1.76);
  CHECK_FALSE(harness::counts_as_truth(T, 0.5 * (lo + hi), o));
  CHECK(harness::in_view(T, lo, hi, o));
  // Directly under the sensor: every part of the box is below -7 deg.
  CHECK_FALSE(harness::in_view(T, {-0.25, -0.25, 0.0}, {0.25, 0.25, 1.75}, o));
  // A box that reaches 11 m is in view; one that begins beyond it is not.
  CHECK(harness::in_view(T, {10.5, -0.2, 1.5}, {11.5, 0.2, 2.0}, o));
  CHECK_FALSE(harness::in_view(T, {11.1, -0.2, 1.5}, {11.5, 0.2, 2.0}, o));
  // A sensor inside a box sees it.
  CHECK(harness::in_view(T, {-1, -1, 1}, {1, 1, 3}, o));
}

TEST_CASE("scoring: a detection of an actor outside truth is ignored, neither true nor false",
          "[scoring][mount]") {
  // Two people; the second is not truth (out of view). A detection on each, and one on nothing.
  auto f = frame_of({person(1, 2.0, 0.0), person(2, -1.0, 0.0)});
  f.truth = {0};
  const std::vector<storm::detector::Track> tracks = {track(4, {2.05, 0.0, 1.0}), track(5, {-1.0, 0.1, 1.0}),
                                                      track(6, {0.0, 4.0, 1.0})};
  harness::DetectorResult r;
  harness::BinMap bins;
  harness::score_frame(f, tracks, r, bins);
  const auto p = r.at(0.5);
  CHECK(p.tp == 1);
  CHECK(p.fn == 0);
  CHECK(p.hits == 1);
  CHECK(p.ignored == 1);
  CHECK(p.fp == 1);  // the one on nothing
  CHECK(p.precision == Approx(0.5));
  const auto s = r.at(0.5, harness::Scoring::strict);
  CHECK(s.tp == 1);
  CHECK(s.fp == 1);
  CHECK(s.ignored == 1);
  // Without the ignored rule the detection of person 2 would have been a hit (paper) and a false
  // positive (strict); once person 2 is truth it is a true positive in both.
  f.truth = {0, 1};
  harness::DetectorResult both;
  harness::score_frame(f, tracks, both, bins);
  CHECK(both.at(0.5).tp == 2);
  CHECK(both.at(0.5).ignored == 0);
  CHECK(both.at(0.5, harness::Scoring::strict).fp == 1);
  // frames.csv: the ignored row names its actor and has no cause.
  const auto row = std::find_if(r.rows.begin(), r.rows.end(), [](const auto& x) { return x.det_id == 5; });
  REQUIRE(row != r.rows.end());
  CHECK(row->ignored);
  CHECK(row->belongs == 2);
  CHECK(row->cause.empty());
  // The visible view counts truth with returns only.
  CHECK(r.visible.truth == 1);
  CHECK(r.visible.found[1] == 1);
  harness::DetectorResult dark;
  auto unseen = frame_of({person(1, 2.0, 0.0, 0)});
  harness::score_frame(unseen, {}, dark, bins);
  CHECK(dark.visible.truth == 0);
  CHECK(dark.at(0.5).fn == 1);
}
