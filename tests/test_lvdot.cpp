// LV-DOT-NC's parts: DBSCAN, the planar constant-acceleration Kalman filter, and the detector on
// rendered scenes (a moving box is reported after the consecutive motion tests, a static room
// never is).
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Eigenvalues>

#include "detector/detector.hpp"
#include "detector/lvdot_nc.hpp"
#include "harness/frame_from_scan.hpp"
#include "sim/builtin_scenes.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using Eigen::Vector3d;

TEST_CASE("DBSCAN: two blobs and an outlier", "[lvdot]") {
  std::vector<Vector3d> pts;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) pts.emplace_back(0.1 * i, 0.1 * j, 1.0);  // blob A, 25 points
  for (int i = 0; i < 4; ++i) pts.emplace_back(3.0 + 0.1 * i, 0.0, 1.0);  // blob B, a row of 4
  pts.emplace_back(10, 10, 1);                                            // noise
  const auto cl = detector::dbscan(pts, 0.15, 3);
  REQUIRE(cl.size() == 2);
  CHECK(cl[0].size() == 25);
  CHECK(cl[0].front() == 0);
  CHECK(cl[1].size() == 4);
  CHECK(cl[1].front() == 25);
  // A point within eps of a core point but itself not core is a border point of that cluster.
  pts.emplace_back(3.0 + 0.1 * 3 + 0.14, 0.0, 1.0);
  const auto cl2 = detector::dbscan(pts, 0.15, 3);
  REQUIRE(cl2.size() == 2);
  CHECK(cl2[1].size() == 5);
  // With min_neighbours above the row's density, the row is noise.
  CHECK(detector::dbscan(pts, 0.15, 6).size() == 1);
}

TEST_CASE("planar CA Kalman filter: tracks a constant acceleration within the noise", "[lvdot]") {
  // x = 0.5 a t^2 with a = (1, -0.5) m/s^2, measured at 10 Hz with 5 cm noise for 5 s.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  const Eigen::Vector2d a(1.0, -0.5);
  detector::PlanarCaKf kf(Eigen::Vector2d::Zero(), 0.05, 0.5);  // the truth has no jerk
  double filt2 = 0, raw2 = 0;
  int n_after = 0;
  for (int k = 1; k <= 50; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d z = 0.5 * a * t * t + Eigen::Vector2d(n(rng), n(rng));
    kf.predict(0.1);
    kf.update(z);
    if (t < 2.0) continue;  // settled after 2 s
    filt2 += (kf.position() - 0.5 * a * t * t).squaredNorm();
    raw2 += (z - 0.5 * a * t * t).squaredNorm();
    ++n_after;
  }
  // Steady state: the filter's RMS error is below the raw measurements' (5 cm per axis, 7 cm in 2D).
  const double rms = std::sqrt(filt2 / n_after), raw = std::sqrt(raw2 / n_after);
  INFO("filtered RMS " << rms << " m, raw " << raw << " m");
  CHECK(rms < 0.05);        // below one sigma per axis
  CHECK(rms < 0.75 * raw);  // and a quarter below the raw measurements
  CHECK((kf.velocity() - a * 5.0).norm() < 0.3);
  const Eigen::Matrix<double, 6, 6> P = kf.covariance();
  CHECK((P - P.transpose()).norm() < 1e-12);
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(P).eigenvalues().minCoeff() > 0);
}

TEST_CASE("lvdot-nc: a static room is never dynamic, the demo box is after its motion tests", "[lvdot]") {
  auto room = sim::make_bench_scene(31, 0, 5, 4.0);  // 31 tables, pillars and boxes, nothing moving
  sim::Simulator sim(room.world, room.rig, sim::SimulatorConfig{});
  detector::LvdotNc lv;
  size_t reported = 0;
  for (uint64_t k = 0; k < 35; ++k) reported += lv.process(harness::frame_from_scan(sim.scan(k))).size();
  CHECK(reported == 0);

  auto demo = sim::make_demo_scene(5.0);
  sim::Simulator ds(demo.world, demo.rig, sim::SimulatorConfig{});
  detector::LvdotConfig cfg;
  detector::LvdotNc box(cfg);
  int first = -1;
  for (uint64_t k = 0; k < 40; ++k) {
    const sim::Scan scan = ds.scan(k);
    const auto tracks = box.process(harness::frame_from_scan(scan));
    if (!tracks.empty() && first < 0) {
      first = static_cast<int>(k);
      CHECK((tracks.front().position - scan.truth.front().center).head<2>().norm() < 0.3);
    }
  }
  // The motion test needs `history` earlier clusters, then `consecutive` agreeing tests.
  CHECK(first == cfg.history + cfg.consecutive - 1);
}
