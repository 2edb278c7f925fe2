// Meshes, trajectories and the world's bad-input handling.
#include <catch2/catch.hpp>

#include "sim/world.hpp"

using namespace storm;
using sim::Vec3;

TEST_CASE("primitive meshes have the requested extent and validate", "[mesh]") {
  const auto box = sim::make_box(Vec3(1, 2, 3));
  CHECK(box.triangles.size() == 12);
  CHECK((box.bounds().size() - Vec3(1, 2, 3)).norm() < 1e-6);
  CHECK_NOTHROW(box.validate("box"));
  const auto table = sim::make_table(Vec3(1.8, 0.75, 0.04), 0.74);
  const auto b = table.bounds();
  CHECK(b.max.z() == Approx(0.74).margin(1e-6));
  CHECK(b.min.z() == Approx(0.0).margin(1e-6));
  CHECK(b.size().x() == Approx(1.8).margin(1e-6));
  const auto room = sim::make_room(Vec3(10, 8, 3));
  CHECK(room.bounds().min.z() == Approx(0).margin(1e-6));
  CHECK(room.bounds().max.z() == Approx(3).margin(1e-6));
}

TEST_CASE("degenerate geometry is rejected with the surface's name", "[mesh][errors]") {
  CHECK_THROWS_WITH(sim::make_box(Vec3(1, 0, 1)), Catch::Contains("must be finite and > 0"));
  CHECK_THROWS_WITH(sim::make_cylinder(-1, 1), Catch::Contains("radius"));
  sim::Mesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  sim::World world;
  CHECK_THROWS_WITH(world.add_static("flat-thing", flat),
                    Catch::Contains("flat-thing") && Catch::Contains("degenerate"));
  sim::Mesh bad_index = sim::make_box(Vec3(1, 1, 1));
  bad_index.triangles[3] = {0, 1, 99};
  CHECK_THROWS_WITH(world.add_static("crate", bad_index), Catch::Contains("crate") && Catch::Contains("99"));
  sim::Mesh nan_vertex = sim::make_box(Vec3(1, 1, 1));
  nan_vertex.vertices[2].x() = std::nanf("");
  CHECK_THROWS_WITH(world.add_static("ghost", nan_vertex), Catch::Contains("not finite"));
  sim::Body nobody{"nobody", "box", {}, 0.3f};
  CHECK_THROWS_WITH(world.add_body(nobody), Catch::Contains("no parts"));
}

TEST_CASE("trajectories: exact positions, velocities, and errors outside their interval", "[trajectory]") {
  sim::ConstantVelocityTrajectory cv(sim::make_pose(Vec3(1, 2, 3)), Vec3(0.5, 0, -1), 1.0, 3.0, "cv");
  CHECK((cv.pose(2.0).translation() - Vec3(1.5, 2, 2)).norm() < 1e-12);
  CHECK((cv.linear_velocity(3.0) - Vec3(0.5, 0, -1)).norm() < 1e-9);
  CHECK_THROWS_AS(cv.pose(3.5), std::out_of_range);
  CHECK_THROWS_WITH(cv.pose(0.5),
                    Catch::Contains("trajectory 'cv': time 0.5 s is outside its interval [1, 3] s"));

  sim::WaypointTrajectory wp({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0)}, 1.0, true, 0.0, 100.0, "square");
  CHECK((wp.pose(1.0).translation() - Vec3(1, 0, 0)).norm() < 1e-12);
  CHECK((wp.pose(3.0).translation() - Vec3(2, 1, 0)).norm() < 1e-12);
  const double loop = 4.0 + std::sqrt(8.0);
  CHECK((wp.pose(loop + 1.0).translation() - Vec3(1, 0, 0)).norm() < 1e-9);
  CHECK(wp.linear_velocity(2.5).norm() == Approx(1.0).epsilon(1e-6));
  CHECK_THROWS_WITH(sim::WaypointTrajectory({Vec3(0, 0, 0)}, 1.0, false, 0, 1),
                    Catch::Contains("at least 2"));
  CHECK_THROWS_WITH(sim::WaypointTrajectory({Vec3(0, 0, 0), Vec3(1, 0, 0)}, -1.0, false, 0, 1),
                    Catch::Contains("speed -1 m/s"));

  sim::HoverTrajectory hover(sim::make_pose(Vec3(0, 0, 1)), 0.05, 0, 10);
  for (double t = 0; t < 10; t += 0.37)
    CHECK((hover.pose(t).translation() - Vec3(0, 0, 1)).norm() <= 0.05 * 1.5 + 1e-9);
  CHECK_THROWS_WITH(sim::HoverTrajectory(sim::Pose::Identity(), -1, 0, 1), Catch::Contains("amplitude -1"));
}

TEST_CASE("flight plans: legs from rest to rest at the acceleration asked, heading modes, tilt, loop",
          "[trajectory][platform]") {
  // One 3 m leg at 1 m/s, 2 m/s^2: ramps of T = pi V / (2 a) = 0.785 s covering V T / 2 each, so
  // the leg takes T + L / V.
  sim::FlightPlan plan;
  plan.points = {{0, 0, 1}, {3, 0, 1}};
  plan.speed = 1.0;
  plan.max_accel = 2.0;
  const sim::FlightPlanTrajectory leg(plan, 0.0, 20.0);
  const double T = M_PI / 4.0;
  CHECK(leg.plan_time() == Approx(T + 3.0).epsilon(1e-12));
  CHECK((leg.pose(0).translation() - Vec3(0, 0, 1)).norm() < 1e-12);
  CHECK((leg.pose(T + 3.0).translation() - Vec3(3, 0, 1)).norm() < 1e-9);
  CHECK((leg.pose(10.0).translation() - Vec3(3, 0, 1)).norm() < 1e-9);  // holds the last point
  CHECK(leg.linear_velocity(T + 1.5).x() == Approx(1.0).epsilon(1e-6));  // cruising
  CHECK(leg.linear_velocity(0).norm() < 1e-3);                           // from rest
  // Peak acceleration a_max at T / 2, and the body tilted forward by atan(a / g) there.
  const double h = 1e-3;
  const double acc = (leg.pose(T / 2 + h).translation().x() - 2 * leg.pose(T / 2).translation().x() +
                      leg.pose(T / 2 - h).translation().x()) / (h * h);
  CHECK(acc == Approx(2.0).epsilon(1e-4));
  const Vec3 z_body = leg.pose(T / 2).linear().col(2);
  CHECK(std::atan2(z_body.x(), z_body.z()) == Approx(std::atan(2.0 / 9.81)).epsilon(1e-6));
  plan.tilt = false;
  CHECK(sim::FlightPlanTrajectory(plan, 0, 20).pose(T / 2).linear().isApprox(Eigen::Matrix3d::Identity()));
  // A short leg never reaches the cruise speed: it peaks at sqrt(2 a L / pi).
  plan.points = {{0, 0, 1}, {0.2, 0, 1}};
  const sim::FlightPlanTrajectory hop(plan, 0.0, 20.0);
  const double v_peak = std::sqrt(2 * 2.0 * 0.2 / M_PI);
  CHECK(hop.plan_time() == Approx(2 * M_PI * v_peak / (2 * 2.0)).epsilon(1e-9));
  CHECK(hop.linear_velocity(hop.plan_time() / 2).x() == Approx(v_peak).epsilon(1e-4));
  // Heading along the path: at each waypoint a turn in place at yaw_rate before the next leg.
  plan.points = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}};
  plan.heading = sim::FlightPlan::Heading::path;
  plan.yaw_rate = M_PI / 2;  // 90 deg/s: the 90 deg corner takes 1 s
  plan.tilt = false;
  const sim::FlightPlanTrajectory corner(plan, 0.0, 20.0);
  const double leg1 = T + 1.0;
  const auto yaw = [](const sim::Pose& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); };
  CHECK(yaw(corner.pose(0.5)) == Approx(0.0).margin(1e-12));
  CHECK(yaw(corner.pose(leg1 + 0.5)) == Approx(M_PI / 4).epsilon(1e-9));  // half way round
  CHECK((corner.pose(leg1 + 0.5).translation() - Vec3(1, 0, 1)).norm() < 1e-9);  // in place
  CHECK(yaw(corner.pose(leg1 + 1.0 + 0.5)) == Approx(M_PI / 2).epsilon(1e-9));
  CHECK(corner.plan_time() == Approx(2 * leg1 + 1.0).epsilon(1e-9));
  // A loop comes round: pose(t + plan time) = pose(t).
  plan.loop = true;
  plan.heading = sim::FlightPlan::Heading::fixed;
  const sim::FlightPlanTrajectory loop(plan, 0.0, 100.0);
  for (const double t : {0.3, 1.7, 4.2})
    CHECK(loop.pose(t + loop.plan_time()).isApprox(loop.pose(t), 1e-9));
  // Spin in place: one point, yaw = rate t.
  sim::FlightPlan spin;
  spin.points = {{0, 0, 1}};
  spin.heading = sim::FlightPlan::Heading::spin;
  spin.yaw_rate = 30 * sim::kDegToRad;
  const sim::FlightPlanTrajectory turn(spin, 0.0, 20.0);
  CHECK(yaw(turn.pose(2.0)) == Approx(60 * sim::kDegToRad).epsilon(1e-9));
  CHECK((turn.pose(2.0).translation() - Vec3(0, 0, 1)).norm() < 1e-12);
  // Position hold: the horizontal error has the RMS asked (per axis; 600 s of samples).
  sim::FlightPlan hold;
  hold.points = {{0, 0, 1}};
  hold.hover = 0.05;
  hold.seed = 3;
  const sim::FlightPlanTrajectory hover(hold, 0.0, 600.0);
  double sx = 0, sz = 0;
  int n = 0;
  for (double t = 0; t < 600; t += 0.05, ++n) {
    const Vec3 p = hover.pose(t).translation();
    sx += p.x() * p.x();
    sz += (p.z() - 1) * (p.z() - 1);
  }
  CHECK(std::sqrt(sx / n) == Approx(0.05).epsilon(0.1));
  CHECK(std::sqrt(sz / n) == Approx(0.025).epsilon(0.1));
  // Bad plans name the trajectory and the value.
  sim::FlightPlan bad = plan;
  bad.points = {{0, 0, 1}, {0, 0, 1}};
  CHECK_THROWS_WITH(sim::FlightPlanTrajectory(bad, 0, 1, "sensor"), Catch::Contains("'sensor'") && Catch::Contains("coincide"));
  bad = plan;
  bad.max_accel = 0;
  CHECK_THROWS_WITH(sim::FlightPlanTrajectory(bad, 0, 1, "sensor"), Catch::Contains("max_accel 0"));
}
