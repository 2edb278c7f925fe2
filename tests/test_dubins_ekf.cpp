// The Dubins-plane EKF: Jacobians, convergence on known motions, numerical safety.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "detector/dubins_ekf.hpp"
#include "sim/rng.hpp"

using namespace storm;
using Ekf = detector::DubinsEkf;

TEST_CASE("EKF: the analytic Jacobian equals the numerical one, also at v = 0 and steep climbs", "[ekf]") {
  sim::Rng rng(3, 4);
  for (int trial = 0; trial < 200; ++trial) {
    Ekf::State x;
    x << rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 3), rng.uniform(-M_PI, M_PI),
        rng.uniform(-1.5, 1.5), trial % 10 == 0 ? 0.0 : rng.uniform(0, 6);
    const double dt = rng.uniform(0.01, 0.3);
    const Ekf::Cov F = Ekf::jacobian(x, dt);
    Ekf::Cov N;
    for (int k = 0; k < 6; ++k) {
      Ekf::State a = x, b = x;
      a[k] -= 1e-6;
      b[k] += 1e-6;
      N.col(k) = (Ekf::f(b, dt) - Ekf::f(a, dt)) / 2e-6;
    }
    INFO("state " << x.transpose() << " dt " << dt);
    REQUIRE((F - N).cwiseAbs().maxCoeff() < 1e-7);
  }
}

namespace {
// Tuned to the tests' 3 cm measurement noise and targets that hardly manoeuvre.
detector::EkfConfig gentle() {
  detector::EkfConfig c;
  c.sigma_meas = 0.03;
  c.sigma_accel = 0.3;
  c.sigma_turn = 0.2;
  c.sigma_climb = 0.1;
  return c;
}
}  // namespace

TEST_CASE("EKF: a target at constant velocity is tracked within the measurement noise", "[ekf]") {
  Ekf ekf(gentle());
  sim::Rng rng(1, 1);
  const Eigen::Vector3d v(1.5, -0.8, 0.2), p0(-2, 1, 1);
  ekf.init(p0);
  for (int k = 1; k <= 40; ++k) {
    ekf.predict(0.1);
    const Eigen::Vector3d truth = p0 + v * (0.1 * k);
    ekf.update(truth + 0.03 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
  }
  const Eigen::Vector3d truth = p0 + v * 4.0;
  CHECK((ekf.position() - truth).norm() < 0.06);
  CHECK((ekf.velocity() - v).norm() < 0.15);
  // ... and consistently with its own covariance (3 sigma on the speed).
  CHECK(std::abs(ekf.state()[Ekf::V] - v.norm()) < 3 * std::sqrt(ekf.covariance()(Ekf::V, Ekf::V)));
}

TEST_CASE("EKF: a turning target (2 m/s, 1 rad/s) stays within 0.15 m", "[ekf]") {
  Ekf ekf;
  sim::Rng rng(2, 2);
  auto at = [](double t) {
    return Eigen::Vector3d(2 * std::sin(t), 2 - 2 * std::cos(t), 1.0);
  };  // radius 2 m
  ekf.init(at(0));
  double worst = 0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.1 * k;
    ekf.predict(0.1);
    ekf.update(at(t) + 0.03 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
    if (k > 10) worst = std::max(worst, (ekf.position() - at(t)).norm());
  }
  CHECK(worst < 0.15);
  CHECK(ekf.state()[Ekf::V] == Approx(2.0).margin(0.3));
}

TEST_CASE("EKF: a turning and climbing target (helix, 2 m/s around, 0.4 m/s up) stays within 0.15 m",
          "[ekf]") {
  // Radius 2 m at 1 rad/s while climbing 0.4 m/s: heading rate 1 rad/s, climb angle 11 deg, both
  // inside the model (constant turn and climb rates are its zero-noise motions). Measurement noise
  // 3 cm per axis: a settled filter averages several measurements, so its error stays below the
  // 5-sigma norm of one measurement (0.15 m).
  Ekf ekf;
  sim::Rng rng(4, 4);
  auto at = [](double t) { return Eigen::Vector3d(2 * std::sin(t), 2 - 2 * std::cos(t), 0.5 + 0.4 * t); };
  ekf.init(at(0));
  double worst = 0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.1 * k;
    ekf.predict(0.1);
    ekf.update(at(t) + 0.03 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
    if (k > 20) worst = std::max(worst, (ekf.position() - at(t)).norm());
  }
  INFO("worst steady-state error " << worst << " m");
  CHECK(worst < 0.15);
  CHECK(ekf.state()[Ekf::V] == Approx(std::hypot(2.0, 0.4)).margin(0.3));
  CHECK(ekf.state()[Ekf::PHI] == Approx(std::atan2(0.4, 2.0)).margin(0.1));
}

TEST_CASE("EKF: numerically safe at rest, coasting and climbing straight up", "[ekf]") {
  Ekf ekf(gentle());
  sim::Rng rng(5, 5);
  ekf.init(Eigen::Vector3d(1, 1, 1));
  for (int k = 0; k < 200; ++k) {  // at rest: the heading is unobservable
    ekf.predict(0.1);
    ekf.update(Eigen::Vector3d(1, 1, 1) + 0.03 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
  }
  CHECK(ekf.state().allFinite());
  CHECK(ekf.covariance().allFinite());
  CHECK(ekf.state()[Ekf::V] < 0.2);
  for (int k = 0; k < 50; ++k) ekf.predict(0.1);  // coasting without measurements
  CHECK(ekf.covariance().allFinite());
  CHECK(ekf.covariance().eigenvalues().real().minCoeff() > 0);
  Ekf up;
  up.init(Eigen::Vector3d::Zero());
  for (int k = 1; k <= 40; ++k) {  // straight up at 1 m/s: phi -> pi/2
    up.predict(0.1);
    up.update(Eigen::Vector3d(0, 0, 0.1 * k) +
              0.01 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
  }
  CHECK(up.state().allFinite());
  CHECK(up.velocity().z() == Approx(1.0).margin(0.15));
  CHECK(std::abs(up.state()[Ekf::PHI]) <= M_PI / 2);
}

#include "detector/tracker.hpp"

TEST_CASE("tracker: Algorithm 1 on hand-built cases", "[tracker]") {
  detector::TrackerConfig cfg;
  cfg.confirm_hits = 1;
  cfg.min_speed_2d = 0;  // Algorithm 1 alone: still tracks may be recovered
  auto det = [](double x, double y, double z) {
    detector::Detection d;
    d.centroid = Eigen::Vector3d(x, y, z);
    d.min = d.centroid - Eigen::Vector3d::Constant(0.2);
    d.max = d.centroid + Eigen::Vector3d::Constant(0.2);
    d.points = 50;
    return d;
  };
  detector::Tracker tr(cfg);
  auto t0 = tr.step(0.0, {det(0, 0, 1), det(3, 0, 1)});
  REQUIRE(t0.size() == 2);
  const uint32_t a = t0[0].id, b = t0[1].id;
  CHECK(a != b);
  // Greedy by distance to each estimate's last position: each detection keeps its track.
  auto t1 = tr.step(0.1, {det(3.1, 0, 1), det(0.1, 0, 1)});
  REQUIRE(t1.size() == 2);
  CHECK(t1[0].id == b);
  CHECK(t1[1].id == a);
  // A detection beyond the gate (0.75 m) starts a new track instead of stealing one.
  auto t2 = tr.step(0.2, {det(0.2, 0, 1), det(5.0, 3.0, 1)});
  REQUIRE(t2.size() == 2);
  CHECK(t2[0].id == a);
  CHECK(t2[1].id != a);
  CHECK(t2[1].id != b);
  // Two detections near one estimate: the first in order takes it (Algorithm 1's loop order).
  detector::Tracker one(cfg);
  one.step(0.0, {det(0, 0, 1)});
  auto t3 = one.step(0.1, {det(0.3, 0, 1), det(0.1, 0, 1)});
  REQUIRE(t3.size() == 2);
  CHECK(t3[0].id == 1);
  // 2D recovery: an estimate without a 3D detection takes the 2D cell with its own previous z.
  detector::Tracker rec(cfg);
  rec.step(0.0, {det(1, 1, 1.5)});
  auto t4 = rec.step(0.1, {}, {Eigen::Vector2d(1.05, 1.0)});
  REQUIRE(t4.size() == 1);
  CHECK(t4[0].source == detector::Source::recovered_2d);
  CHECK(t4[0].position.z() == Approx(1.5).margin(0.05));
  CHECK(t4[0].position.x() > 1.0);
  // An unmeasured track coasts, then dies after max_coast.
  CHECK(rec.step(0.3, {}).empty());
  CHECK(rec.live_tracks() == 1);
  rec.step(0.8, {});
  CHECK(rec.live_tracks() == 0);
}

namespace {
// A 3D detection at (x, y, z) with a 0.4 m box.
detector::Detection box_detection(double x, double y, double z) {
  detector::Detection d;
  d.centroid = Eigen::Vector3d(x, y, z);
  d.min = d.centroid - Eigen::Vector3d::Constant(0.2);
  d.max = d.centroid + Eigen::Vector3d::Constant(0.2);
  return d;
}
}  // namespace

TEST_CASE("fusion: a 2D detection recovers only a track without a 3D match, never spawns one",
          "[tracker][fusion]") {
  detector::TrackerConfig cfg;
  cfg.confirm_hits = 1;
  cfg.min_speed_2d = 0;  // Algorithm 1 alone (the speed rule is checked below)
  const auto det = box_detection;
  detector::Tracker tr(cfg);
  tr.step(0.0, {det(0, 0, 1.2), det(3, 0, 0.9)});
  REQUIRE(tr.live_tracks() == 2);
  // Track 1 gets its 3D detection; the 2D cell beside it must not touch it. Track 2 has none: the
  // 2D cell recovers it with z from its own estimate. A 2D cell far from all tracks spawns nothing.
  const auto out =
      tr.step(0.1, {det(0.05, 0, 1.2)},
              {Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(3.1, 0.0), Eigen::Vector2d(-4.0, 4.0)});
  REQUIRE(out.size() == 2);
  CHECK(out[0].source == detector::Source::detection_3d);
  CHECK(out[0].position.x() == Approx(0.05).margin(0.05));
  CHECK(out[1].source == detector::Source::recovered_2d);
  CHECK(out[1].position.x() == Approx(3.1).margin(0.1));
  CHECK(out[1].position.z() == Approx(0.9).margin(0.02));
  CHECK(tr.live_tracks() == 2);  // nothing spawned at (-4, 4)
  // Only 2D cells, nowhere near a track: still nothing.
  detector::Tracker empty(cfg);
  CHECK(empty.step(0.0, {}, {Eigen::Vector2d(1, 1)}).empty());
  CHECK(empty.live_tracks() == 0);
  // Our track-life rules: a still track is not recovered (min_speed_2d), nor is a tentative one.
  detector::TrackerConfig strict;
  strict.confirm_hits = 2;
  strict.min_speed_2d = 0.3;
  detector::Tracker still(strict);
  still.step(0.0, {det(1, 1, 1)});
  CHECK(still.step(0.1, {}, {Eigen::Vector2d(1.0, 1.0)}).empty());  // tentative (1 hit of 2)
  still.step(0.2, {det(1, 1, 1)});                                  // confirmed, but not moving
  CHECK(still.step(0.3, {}, {Eigen::Vector2d(1.0, 1.0)}).empty());
  // With explained_2d, a cell beside a 3D detection recovers nothing even for an unassigned track.
  cfg.explained_2d = true;
  detector::Tracker ex(cfg);
  ex.step(0.0, {det(0, 0, 1), det(0.9, 0, 1)});
  const auto o2 = ex.step(0.1, {det(0.0, 0, 1)}, {Eigen::Vector2d(0.5, 0.0)});
  REQUIRE(o2.size() == 1);
  CHECK(o2[0].source == detector::Source::detection_3d);
}

TEST_CASE("fusion: explain_radius frees a second person's blob beside another's cluster", "[tracker][fusion]") {
  const auto det = box_detection;
  detector::TrackerConfig cfg;
  cfg.confirm_hits = 1;
  cfg.min_speed_2d = 0;
  cfg.explained_2d = true;
  // Two people 0.7 m apart with their own tracks; then a 3D detection of the first only, and a
  // blob on each. With the gate (0.75 m) both blobs are explained and nothing is recovered; with
  // explain_radius 0.55 only the first person's blob is, and the second's recovers its track with
  // z from the estimate (eq. 8).
  for (const double radius : {0.0, 0.55}) {
    cfg.explain_radius = radius;
    detector::Tracker tr(cfg);
    tr.step(0.0, {det(0, 0, 1), det(0.7, 0, 1.1)});
    const auto out =
        tr.step(0.1, {det(0.02, 0, 1)}, {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.72, 0.0)});
    REQUIRE(out.size() == (radius > 0 ? 2u : 1u));
    CHECK(out[0].source == detector::Source::detection_3d);
    if (radius > 0) {
      CHECK(out[1].source == detector::Source::recovered_2d);
      CHECK(out[1].position.x() == Approx(0.72).margin(0.05));
      CHECK(out[1].position.z() == Approx(1.1).margin(0.01));
    }
  }
  cfg.explain_radius = -0.1;
  CHECK_THROWS_WITH(detector::Tracker(cfg), Catch::Contains("tracker.explain_radius"));
}

TEST_CASE("tracker: report_coasting reports a confirmed estimate at its prediction while it coasts",
          "[tracker]") {
  const auto det = box_detection;
  for (const bool coasting : {false, true}) {
    detector::TrackerConfig cfg;  // confirm_hits 3, max_coast 0.5 s
    cfg.report_coasting = coasting;
    detector::Tracker tr(cfg);
    // 1 m/s along x, measured at 10 Hz: unconfirmed for two steps, reported from the third.
    CHECK(tr.step(0.0, {det(0.0, 0, 1)}).empty());
    CHECK(tr.step(0.1, {det(0.1, 0, 1)}).empty());
    for (int k = 2; k <= 10; ++k) REQUIRE(tr.step(0.1 * k, {det(0.1 * k, 0, 1)}).size() == 1);
    // No detection at 1.1 s: reported at its prediction (about 1.1 m) only with report_coasting.
    const auto coast = tr.step(1.1, {});
    if (!coasting) {
      CHECK(coast.empty());
      continue;
    }
    REQUIRE(coast.size() == 1);
    CHECK(coast[0].source == detector::Source::predicted);
    CHECK(coast[0].position.x() == Approx(1.1).margin(0.05));
    CHECK(coast[0].velocity.x() == Approx(1.0).margin(0.2));
    CHECK(tr.step(1.5, {}).size() == 1);  // 0.5 s since its last measurement: still coasting
    CHECK(tr.step(1.6, {}).empty());      // past max_coast: dropped
    CHECK(tr.live_tracks() == 0);
  }
  // A tentative estimate (fewer than confirm_hits) is never reported by coasting.
  detector::TrackerConfig cfg;
  cfg.report_coasting = true;
  detector::Tracker tr(cfg);
  tr.step(0.0, {det(0, 0, 1)});
  CHECK(tr.step(0.1, {}).empty());
}
