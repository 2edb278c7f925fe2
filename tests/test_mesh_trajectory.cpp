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
