// The simulator against exact answers in tiny analytic scenes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "sim/builtin_scenes.hpp"
#include "sim/writers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using sim::Vec3;

namespace {
struct RangeResiduals {
  double max_abs = 0, mean = 0, stddev = 0;
  size_t n = 0;
};
RangeResiduals room_residuals(const sim::Scan& scan, const Vec3& room) {
  RangeResiduals r;
  std::vector<double> res;
  for (const auto& p : scan.points) {
    const sim::Pose T = scan.sensor_poses.at(scan.t_start + p.t);
    const Vec3 ps(p.x, p.y, p.z);
    const Vec3 d = T.linear() * ps.normalized();
    res.push_back(ps.norm() - test::ray_to_room(T.translation(), d, room));
  }
  r.n = res.size();
  for (double x : res) {
    r.max_abs = std::max(r.max_abs, std::abs(x));
    r.mean += x / double(r.n);
  }
  for (double x : res) r.stddev += (x - r.mean) * (x - r.mean) / double(r.n - 1);
  r.stddev = std::sqrt(r.stddev);
  return r;
}
}  // namespace

TEST_CASE("box room, noise off: every range equals the exact ray-wall distance within 1 mm", "[sim]") {
  const Vec3 room(6.0, 4.0, 3.0);
  const std::vector<std::pair<Vec3, Vec3>> placements = {
      {Vec3(0, 0, 0.5), Vec3::Zero()},
      {Vec3(1.3, -0.7, 1.1), Vec3(0.2, -0.1, 0.8)},  // off-centre, tilted mount
      {Vec3(-2.5, 1.5, 2.5), Vec3(M_PI, 0, 0)},      // upside down near a corner
  };
  for (const bool mesh : {false, true}) {  // the analytic room and the same room as triangles
    for (const auto& [at, rpy] : placements) {
      auto scene = test::make_room_scene(room, at, rpy, mesh);
      sim::Simulator simulator(scene.world, scene.rig, test::noiseless());
      const sim::Scan scan = simulator.scan(3);
      const auto r = room_residuals(scan, room);
      INFO("sensor at " << at.transpose() << " rpy " << rpy.transpose()
                        << (mesh ? " mesh room" : " analytic room"));
      CHECK(r.n == 20000);
      CHECK(r.max_abs < 1e-3);
      // Intensity from the face's normal: 255 * reflectivity * |cos incidence| with the axis-aligned normals.
      for (const auto& p : scan.points) {
        const sim::Pose T = scan.sensor_poses.at(scan.t_start + p.t);
        const Vec3 w = T * Vec3(p.x, p.y, p.z), d = (w - T.translation()).normalized();
        const Vec3 lo(-room.x() / 2, -room.y() / 2, 0), hi(room.x() / 2, room.y() / 2, room.z());
        int axis = 0;
        double gap = 1e9;
        for (int k = 0; k < 3; ++k)
          for (double plane : {lo[k], hi[k]})
            if (std::abs(w[k] - plane) < gap) gap = std::abs(w[k] - plane), axis = k;
        REQUIRE(p.intensity ==
                Approx(255.0 * scene.world.statics()[0].reflectivity * std::abs(d[axis])).margin(0.05));
      }
    }
  }
}

TEST_CASE("box room, range noise on: residuals have sigma 2 cm +- 10 % and no bias", "[sim]") {
  const Vec3 room(6.0, 4.0, 3.0);
  auto scene = test::make_room_scene(room, Vec3(0.4, 0.2, 0.6));
  sim::SimulatorConfig cfg = test::noiseless();
  cfg.sensor.range_sigma = 0.02;
  cfg.seed = 11;
  sim::Simulator simulator(scene.world, scene.rig, cfg);
  for (uint64_t k : {0, 1}) {
    const auto r = room_residuals(simulator.scan(k), room);
    CHECK(r.stddev == Approx(0.02).margin(0.002));
    CHECK(std::abs(r.mean) < 0.001);
  }
}

TEST_CASE("closed room: 20000 +- 1 % points per frame, all in the field of view, times increasing", "[sim]") {
  auto scene = test::make_room_scene(Vec3(10, 10, 3), Vec3(0, 0, 0.5));
  sim::SimulatorConfig cfg;  // default noise on
  sim::Simulator simulator(scene.world, scene.rig, cfg);
  for (uint64_t k : {0, 1, 17}) {
    const sim::Scan scan = simulator.scan(k);
    CHECK(scan.points.size() >= 19800);
    CHECK(scan.points.size() <= 20200);
    CHECK(scan.stamp == Approx(scan.t_start + 0.1 - 5e-6).margin(1e-12));
    CHECK(scan.t_start == Approx(0.1 * double(k)).margin(1e-12));
    float last = -1.f;
    for (const auto& p : scan.points) {
      const double el = std::atan2(double(p.z), std::hypot(double(p.x), double(p.y))) * sim::kRadToDeg;
      REQUIRE(el >= -7.0 - 1e-3);
      REQUIRE(el <= 52.0 + 1e-3);
      REQUIRE(p.t > last);
      REQUIRE(p.t >= 0.f);
      REQUIRE(p.t < 0.1f);
      REQUIRE(p.line < 4);
      last = p.t;
    }
  }
}

TEST_CASE("a box moving at 5 m/s: each return lies on the box where it was at that point's own time",
          "[sim][motion]") {
  const Vec3 room(10, 10, 3), size(0.6, 0.6, 1.0), c0(-2.0, 2.5, 0.5), v(5.0, 0, 0);
  auto scene = test::make_room_scene(room, Vec3(0, 0, 0.5));
  sim::Body box{"box", "box", {}, 0.3f};
  box.parts.push_back({"box", sim::make_box(size),
                       std::make_shared<sim::ConstantVelocityTrajectory>(sim::make_pose(c0), v, 0.0, 2.0)});
  const uint32_t id = scene.world.add_body(box);
  sim::Simulator simulator(scene.world, scene.rig, test::noiseless());
  const sim::Scan scan = simulator.scan(4);  // t = 0.4 .. 0.5 s: the box passes near x = 0
  size_t on_box = 0, off_at_start = 0, off_at_end = 0;
  double worst = 0, x_lo = 1e9, x_hi = -1e9;
  for (const auto& p : scan.points) {
    if (p.label != id) continue;
    ++on_box;
    const Vec3 w = test::world_point(scan, p);
    const double t = scan.t_start + p.t;
    x_lo = std::min(x_lo, w.x());
    x_hi = std::max(x_hi, w.x());
    worst = std::max(worst, std::abs(test::box_signed_distance(w, c0 + v * t, size)));
    off_at_start += std::abs(test::box_signed_distance(w, c0 + v * scan.t_start, size)) > 0.01;
    off_at_end += std::abs(test::box_signed_distance(w, c0 + v * scan.stamp, size)) > 0.01;
  }
  REQUIRE(on_box > 100);
  CHECK(worst < 1e-3);
  // Smeared across the scan: the returns span more than the box's 0.6 m along the motion (the
  // elevation sweep crosses the box twice per scan, so not the full 0.5 m it moves), and many are not
  // on the box as it was at either end of the scan (those on the face towards the sensor stay on
  // its plane, so not all).
  CHECK(x_hi - x_lo > 0.6 + 0.1);
  CHECK(off_at_start > on_box / 3);
  CHECK(off_at_end > on_box / 3);
}

TEST_CASE("a moving sensor: each ray starts from the pose at its own firing time", "[sim][motion]") {
  const Vec3 room(8, 6, 3);
  auto scene = test::make_room_scene(room, Vec3::Zero());
  scene.rig.platform = std::make_shared<sim::ConstantVelocityTrajectory>(
      sim::make_pose(Vec3(-1, 0, 1), 0, 0, 0.3), Vec3(3.0, 0.5, 0.2), 0.0, 2.0);
  sim::Simulator simulator(scene.world, scene.rig, test::noiseless());
  const sim::Scan scan = simulator.scan(5);
  CHECK(room_residuals(scan, room).max_abs < 1e-3);
  // With only the stamp's pose (no de-skewing) the points are off by up to 3 m/s * 0.1 s.
  double worst = 0;
  for (const auto& p : scan.points) {
    const Vec3 w = scan.T_world_sensor * Vec3(p.x, p.y, p.z);
    const Vec3 o = scan.T_world_sensor.translation();
    worst = std::max(worst, std::abs((w - o).norm() - test::ray_to_room(o, (w - o).normalized(), room)));
  }
  CHECK(worst > 0.1);
  // Odometry: the platform's velocity in the sensor frame.
  const Vec3 v_body = scan.T_world_sensor.linear().transpose() * Vec3(3.0, 0.5, 0.2);
  CHECK((scan.odometry.v_body - v_body).norm() < 1e-6);
  CHECK(scan.odometry.w_body.norm() < 1e-9);
}

TEST_CASE("estimated odometry: the true pose of latency ago, drifting with the distance flown", "[sim][platform]") {
  const Vec3 room(8, 6, 3);
  auto scene = test::make_room_scene(room, Vec3::Zero());
  const Vec3 v(1.5, 0.0, 0.0);
  scene.rig.platform = std::make_shared<sim::ConstantVelocityTrajectory>(sim::make_pose(Vec3(-2, 0, 1)), v, 0.0, 3.0);
  sim::SimulatorConfig cfg = test::noiseless();
  // Exact: no estimated track, the odometry pose is the true one.
  {
    sim::Simulator exact(scene.world, scene.rig, cfg);
    const sim::Scan s = exact.scan(10);
    CHECK(s.odometry.poses.poses.empty());
    CHECK(s.odometry.T_world_sensor.isApprox(s.T_world_sensor));
  }
  // Drift only: the estimate is off by drift x distance flown (1.5 m/s x t), horizontally.
  cfg.odometry.estimated = true;
  cfg.odometry.drift = 0.01;
  sim::Simulator drifting(scene.world, scene.rig, cfg);
  for (const uint64_t k : {5u, 20u}) {
    const sim::Scan s = drifting.scan(k);
    REQUIRE(s.odometry.poses.poses.size() == s.sensor_poses.poses.size());
    const Vec3 off = s.odometry.T_world_sensor.translation() - s.T_world_sensor.translation();
    CHECK(off.norm() == Approx(0.01 * 1.5 * s.stamp).epsilon(1e-3));
    CHECK(std::abs(off.z()) < 1e-12);
    CHECK(drifting.distance_flown(s.stamp) == Approx(1.5 * s.stamp).epsilon(1e-9));
    // Within the scan the estimate moves as the truth does.
    const Vec3 true_move = s.sensor_poses.poses.back().translation() - s.sensor_poses.poses.front().translation();
    const Vec3 est_move = s.odometry.poses.poses.back().translation() - s.odometry.poses.poses.front().translation();
    CHECK((true_move - est_move).norm() < 1e-9);
  }
  // Latency only: the estimate is where the sensor was `latency` ago.
  cfg.odometry.drift = 0;
  cfg.odometry.latency = 0.05;
  sim::Simulator late(scene.world, scene.rig, cfg);
  const sim::Scan s = late.scan(10);
  CHECK((s.odometry.T_world_sensor.translation() - (s.T_world_sensor.translation() - 0.05 * v)).norm() < 1e-9);
  // Noise: drawn per scan from the seed (same seed, same estimate), about position_sigma.
  cfg.odometry.latency = 0;
  cfg.odometry.position_sigma = 0.01;
  sim::Simulator noisy(scene.world, scene.rig, cfg), again(scene.world, scene.rig, cfg);
  double sq = 0;
  for (uint64_t k = 0; k < 25; ++k) {
    const sim::Scan a = noisy.scan(k), b = again.scan(k);
    CHECK(a.odometry.T_world_sensor.isApprox(b.odometry.T_world_sensor));
    sq += (a.odometry.T_world_sensor.translation() - a.T_world_sensor.translation()).squaredNorm();
  }
  CHECK(std::sqrt(sq / 25 / 3) == Approx(0.01).epsilon(0.4));
}

TEST_CASE("labels name the body hit, ground truth counts and boxes agree with the returns", "[sim][labels]") {
  const Vec3 room(10, 10, 3);
  auto scene = test::make_room_scene(room, Vec3(0, 0, 0.5));
  const Vec3 sa(0.5, 0.5, 1.8), sb(0.4, 0.8, 0.6), ca(2.0, 0.0, 0.9), cb(-1.5, -1.5, 0.3);
  const Vec3 va(0, 1.0, 0), vb(-0.5, 0, 0);
  for (auto [size, c, v] : {std::tuple{sa, ca, va}, std::tuple{sb, cb, vb}}) {
    sim::Body b{"b", "box", {}, 0.3f};
    b.parts.push_back({"p", sim::make_box(size),
                       std::make_shared<sim::ConstantVelocityTrajectory>(sim::make_pose(c), v, 0.0, 2.0)});
    scene.world.add_body(b);
  }
  sim::Simulator simulator(scene.world, scene.rig, test::noiseless());
  const sim::Scan scan = simulator.scan(2);
  const Vec3 sizes[2] = {sa, sb}, c0[2] = {ca, cb}, vel[2] = {va, vb};
  std::vector<uint32_t> count(3, 0);
  for (const auto& p : scan.points) {
    ++count.at(p.label);
    const Vec3 w = test::world_point(scan, p);
    if (p.label == 0) {  // on the room's walls, floor or ceiling
      const Vec3 o = scan.T_world_sensor.translation();
      REQUIRE(std::abs((w - o).norm() - test::ray_to_room(o, (w - o).normalized(), room)) < 1e-3);
    } else {
      const size_t k = p.label - 1;
      REQUIRE(std::abs(test::box_signed_distance(w, c0[k] + vel[k] * (scan.t_start + p.t), sizes[k])) < 1e-3);
    }
  }
  REQUIRE(scan.truth.size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    const auto& t = scan.truth[k];
    CHECK(t.id == k + 1);
    CHECK(t.returns == count[k + 1]);
    CHECK(t.returns > 50);
    const Vec3 c = c0[k] + vel[k] * scan.stamp;
    CHECK((t.center - c).norm() < 1e-5);
    CHECK((t.center - t.box.center()).norm() < 1e-12);
    CHECK((t.box.size() - sizes[k]).norm() < 1e-5);
    CHECK((t.velocity - vel[k]).norm() < 1e-4);
  }
}

TEST_CASE("same seed, same bytes, another seed, other noise", "[sim][determinism]") {
  auto bytes = [](uint64_t seed) {
    auto scene = sim::make_demo_scene(1.0);
    sim::SimulatorConfig cfg;
    cfg.seed = seed;
    cfg.sensor.dropout = 0.05;
    cfg.velocity_sigma = 0.01;
    sim::Simulator simulator(scene.world, scene.rig, cfg);
    std::string out;
    for (uint64_t k = 0; k < 3; ++k) {
      const auto s = simulator.scan(k);
      out += sim::encode_pcd(s) + sim::encode_kitti_label(s) + sim::kitti_pose_line(s.T_world_sensor);
      out += std::to_string(s.odometry.v_body.x());
    }
    return out;
  };
  const std::string a = bytes(7), b = bytes(7), c = bytes(8);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("dropout removes about the requested share of returns", "[sim]") {
  auto scene = test::make_room_scene(Vec3(10, 10, 3), Vec3(0, 0, 0.5));
  sim::SimulatorConfig cfg;
  cfg.sensor.dropout = 0.2;
  sim::Simulator simulator(scene.world, scene.rig, cfg);
  CHECK(double(simulator.scan(0).points.size()) == Approx(16000).margin(300));
}

TEST_CASE("no returns: rays that leave the max range or start in the blind zone give no point", "[sim]") {
  auto scene = test::make_room_scene(Vec3(100, 100, 3), Vec3(0, 0, 0.5));
  sim::SimulatorConfig cfg = test::noiseless();
  cfg.sensor.max_range = 20;
  sim::Simulator simulator(scene.world, scene.rig, cfg);
  const sim::Scan scan = simulator.scan(0);
  CHECK(scan.points.size() < 20000);
  CHECK(scan.points.size() > 1000);
  for (const auto& p : scan.points) REQUIRE(Vec3(p.x, p.y, p.z).norm() <= 20.0 + 1e-4);

  auto tight = test::make_room_scene(Vec3(10, 10, 3), Vec3(0, 0, 0.05));  // floor 5 cm below
  sim::Simulator s2(tight.world, tight.rig, test::noiseless());
  for (const auto& p : s2.scan(0).points) REQUIRE(Vec3(p.x, p.y, p.z).norm() >= 0.1);
}

TEST_CASE("trajectories must cover the simulated time, errors name the trajectory", "[sim][errors]") {
  auto scene = sim::make_demo_scene(1.0);
  sim::Simulator simulator(scene.world, scene.rig, sim::SimulatorConfig{});
  CHECK_NOTHROW(simulator.check_covers(10));
  CHECK_THROWS_WITH(simulator.check_covers(20),
                    Catch::Contains("trajectory 'sensor'") && Catch::Contains("[0, 1.999995] s"));
  CHECK_THROWS_WITH(simulator.scan(25), Catch::Contains("outside its interval"));
}

TEST_CASE("the world stays consistent after bad input", "[sim][errors]") {
  // No static surface at all: rays just find nothing, frame after frame.
  sim::World empty;
  sim::SensorRig rig{std::make_shared<sim::StaticTrajectory>(sim::Pose::Identity()), sim::Pose::Identity()};
  sim::Simulator s0(empty, rig, sim::SimulatorConfig{});
  CHECK(s0.scan(0).points.empty());
  CHECK(s0.scan(1).points.empty());

  // A body whose second part is degenerate is rejected whole; the world goes on without it.
  auto scene = test::make_room_scene(Vec3(6, 6, 3), Vec3(0, 0, 0.5));
  sim::Body bad{"bad", "box", {}, 0.3f};
  auto still = std::make_shared<sim::StaticTrajectory>(sim::make_pose(Vec3(1.5, 0, 0.5)));
  bad.parts.push_back({"ok", sim::make_box(Vec3(0.3, 0.3, 0.3)), still});
  bad.parts.push_back({"broken", sim::make_box(Vec3(0.3, 0.3, 0.3)), nullptr});
  CHECK_THROWS_WITH(scene.world.add_body(bad), Catch::Contains("part 'broken' has no trajectory"));
  CHECK(scene.world.bodies().empty());
  sim::Simulator s1(scene.world, scene.rig, test::noiseless());
  for (const auto& p : s1.scan(0).points) REQUIRE(p.label == 0);

  // A trajectory that ends mid-run: the failing interval is not left half-placed for a cast.
  sim::Body brief{"brief", "box", {}, 0.3f};
  brief.parts.push_back(
      {"p", sim::make_box(Vec3(0.3, 0.3, 0.3)),
       std::make_shared<sim::StaticTrajectory>(sim::make_pose(Vec3(1.5, 0, 0.5)), "brief", 0.0, 0.15)});
  scene.world.add_body(brief);
  CHECK_NOTHROW(scene.world.set_interval(0.0, 0.1));
  CHECK_THROWS_AS(scene.world.set_interval(0.1, 0.2), std::out_of_range);
  std::vector<sim::RayHit> hits;
  CHECK_THROWS_AS(scene.world.cast({sim::Ray{}}, hits), std::logic_error);
}

TEST_CASE("beam footprint: mixed returns between two objects less than mix_gap apart, none otherwise",
          "[sim]") {
  // A 0.2 m slab 2 m wide and tall in front of the wall x = 5, seen from the room's centre.
  auto between = [](double slab_front, double divergence) {
    auto scene = test::make_room_scene(Vec3(10, 10, 3), Vec3(0, 0, 1.0));
    sim::Mesh slab;
    slab.append(sim::make_box(Vec3(0.2, 2.0, 2.0)), sim::make_pose(Vec3(slab_front + 0.1, 0, 1.0)));
    scene.world.add_static("slab", slab);
    sim::SimulatorConfig cfg = test::noiseless();
    cfg.sensor.beam_divergence_deg = divergence;
    sim::Simulator simulator(scene.world, scene.rig, cfg);
    int n = 0, on_slab = 0;
    for (uint64_t k = 0; k < 3; ++k) {
      const sim::Scan scan = simulator.scan(k);
      for (const auto& p : scan.points) {
        const Vec3 w = test::world_point(scan, p);
        if (std::abs(w.y()) > 1.2 || w.z() < 0.05 || w.z() > 2.2) continue;
        if (std::abs(w.x() - slab_front) < 0.005) ++on_slab;
        if (w.x() > slab_front + 0.01 && w.x() < 4.99) ++n;  // neither on the slab's face nor on the wall
      }
    }
    return std::pair<int, int>{n, on_slab};
  };
  const auto [thin, thin_slab] = between(4.4, 0.0);
  CHECK(thin == 0);  // a thin beam: every return on a surface
  const auto [mixed, slab_returns] = between(4.4, 1.0);
  CHECK(mixed > 20);                      // the slab's edges, 0.4-0.6 m before the wall
  CHECK(mixed < slab_returns / 10);       // only where the footprint straddles an edge
  CHECK(between(2.8, 1.0).first == 0);    // 2 m before the wall: two echoes apart, no mixing
  sim::Mid360Config bad;
  bad.beam_divergence_deg = 3;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("beam_divergence_deg") && Catch::Contains("0 .. 2"));
}
