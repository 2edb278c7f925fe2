// Clustering dynamic points into detections, and the two noise filters.
#include <catch2/catch.hpp>

#include "detector/clustering.hpp"
#include "sim/rng.hpp"

using namespace storm;
using Eigen::Vector3d;

namespace {
std::vector<Vector3d> blob(const Vector3d& c, const Vector3d& half, int n, uint64_t seed) {
  sim::Rng rng(seed, 0);
  std::vector<Vector3d> p;
  for (int i = 0; i < n; ++i)
    p.push_back(c + Vector3d(rng.uniform(-1, 1) * half.x(), rng.uniform(-1, 1) * half.y(),
                             rng.uniform(-1, 1) * half.z()));
  return p;
}
}  // namespace

TEST_CASE("clustering: separate blobs give one detection each, at their exact centroids", "[cluster]") {
  auto a = blob(Vector3d(1, 2, 1), Vector3d(0.2, 0.2, 0.8), 150, 1);
  auto b = blob(Vector3d(4, -1, 1), Vector3d(0.25, 0.25, 0.1), 40, 2);
  std::vector<Vector3d> pts = a;
  pts.insert(pts.end(), b.begin(), b.end());
  Vector3d ca = Vector3d::Zero(), cb = Vector3d::Zero();
  for (const auto& p : a) ca += p / 150.0;
  for (const auto& p : b) cb += p / 40.0;
  detector::ClusterConfig cfg;
  const auto dets = detector::cluster_detections(pts, {}, cfg);
  REQUIRE(dets.size() == 2);
  const auto& da = dets[0].points == 150 ? dets[0] : dets[1];
  const auto& db = dets[0].points == 150 ? dets[1] : dets[0];
  CHECK((da.centroid - ca).norm() < 1e-12);
  CHECK((db.centroid - cb).norm() < 1e-12);
  CHECK(da.max.z() - da.min.z() > 1.4);
  // The order of the input does not change the output.
  std::reverse(pts.begin(), pts.end());
  const auto again = detector::cluster_detections(pts, {}, cfg);
  REQUIRE(again.size() == 2);
  CHECK((again[0].centroid - dets[0].centroid).norm() < 1e-12);
}

TEST_CASE("clustering: points join through touching voxels, not across a gap", "[cluster]") {
  detector::ClusterConfig cfg;
  cfg.min_density = 0;
  std::vector<Vector3d> chain, gapped;
  for (int i = 0; i < 20; ++i) chain.emplace_back(0.15 * i + 0.01, 0.05, 0.05);   // neighbours 0.15 m apart
  for (int i = 0; i < 20; ++i) gapped.emplace_back(0.45 * i + 0.01, 0.05, 0.05);  // 0.45 m: a voxel between
  cfg.min_points = 1;
  CHECK(detector::cluster_detections(chain, {}, cfg).size() == 1);
  CHECK(detector::cluster_detections(gapped, {}, cfg).size() == 20);
}

TEST_CASE("clustering: sparse noise and clusters hugging static points are dropped", "[cluster]") {
  detector::ClusterConfig cfg;
  // A compact person-sized blob passes; a thin diagonal streak of as many points across a
  // 2 x 2 x 1 m box (the noise a grazing view of a large surface leaves) does not.
  const auto person = blob(Vector3d(0, 0, 1), Vector3d(0.2, 0.2, 0.8), 60, 3);
  std::vector<Vector3d> sparse;
  for (int i = 0; i < 60; ++i) sparse.emplace_back(-3 + i / 30.0, 3 + i / 30.0, 0.5 + i / 60.0);
  detector::ClusterStats st;
  CHECK(detector::cluster_detections(person, {}, cfg).size() == 1);
  CHECK(detector::cluster_detections(sparse, {}, cfg, &st).empty());
  CHECK(st.too_sparse == 1);
  CHECK(detector::cluster_detections({Vector3d(0, 0, 0), Vector3d(0.01, 0, 0)}, {}, cfg, &st).empty());
  CHECK(st.too_small == 1);
  // Dynamic points lying on a static surface (a wall's noise): most touch static points.
  std::vector<Vector3d> wall, on_wall;
  for (int i = 0; i < 30; ++i)
    for (int k = 0; k < 10; ++k) wall.emplace_back(5.0, -1 + 0.07 * i, 0.2 + 0.1 * k);
  for (int i = 0; i < 20; ++i) on_wall.emplace_back(5.02, -0.5 + 0.02 * i, 0.5 + 0.02 * i);
  CHECK(detector::cluster_detections(on_wall, wall, cfg, &st).empty());
  CHECK(st.touching_static == 1);
  cfg.nn_check = false;
  CHECK(detector::cluster_detections(on_wall, wall, cfg).size() == 1);
}

TEST_CASE("clustering: nn_subtract takes the points beside static ones out of a cluster, not the cluster",
          "[cluster]") {
  // A 25-point column 1 m from a wall's plane, its lowest 10 points at x = 4.9 .. 5.0 beside the
  // wall (x = 5.1, within 0.2 m), the other 15 at x = 4.5 (0.6 m off).
  std::vector<Vector3d> wall, column;
  for (int i = 0; i < 30; ++i)
    for (int k = 0; k < 20; ++k) wall.emplace_back(5.1, -1 + 0.07 * i, 0.1 * k);
  for (int k = 0; k < 10; ++k) column.emplace_back(4.95, 0.0, 0.5 + 0.02 * k);
  for (int k = 0; k < 15; ++k) column.emplace_back(4.75, 0.0, 0.7 + 0.02 * k);
  detector::ClusterConfig cfg;
  cfg.min_points = 3;
  cfg.min_density = 0;
  detector::ClusterStats st;
  // Dropping (the default): 10 of 25 touch, under max_touching 0.6, so the whole cluster stays.
  auto dropped = detector::cluster_detections(column, wall, cfg, &st);
  REQUIRE(dropped.size() == 1);
  CHECK(dropped[0].points == 25);
  CHECK(st.subtracted == 0);
  // Subtracting: the 10 touching points leave; the detection is the 15 free ones, at their centroid.
  cfg.nn_subtract = true;
  auto kept = detector::cluster_detections(column, wall, cfg, &st);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].points == 15);
  CHECK(st.subtracted == 10);
  CHECK(kept[0].centroid.x() == Approx(4.75));
  CHECK(kept[0].centroid.z() == Approx(0.7 + 0.02 * 7));
  CHECK(kept[0].min.z() == Approx(0.7));
  // With a point floor over what is left, the cluster is lost beside the wall.
  cfg.min_points = 20;
  CHECK(detector::cluster_detections(column, wall, cfg, &st).empty());
  CHECK(st.too_small == 1);
  cfg.nn_subtract = false;
  CHECK(detector::cluster_detections(column, wall, cfg).size() == 1);
  // nn_check off: nothing is subtracted either.
  cfg.nn_subtract = true;
  cfg.nn_check = false;
  CHECK(detector::cluster_detections(column, wall, cfg).size() == 1);
}
