#include "sim/builtin_scenes.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/rng.hpp"

namespace storm::sim {

namespace {
constexpr double kRoomX = 10.0, kRoomY = 10.0, kRoomZ = 3.0;

SensorRig static_rig(double duration) {
  return {std::make_shared<StaticTrajectory>(make_pose(Vec3(0, 0, 0.5)), "sensor", 0.0, duration),
          Pose::Identity()};
}

Body moving_box(std::string name, const Vec3& size, std::vector<Vec3> points, double speed, double duration) {
  Body b;
  b.name = name;
  b.kind = "box";
  b.parts.push_back(
      {"box", make_box(size),
       std::make_shared<WaypointTrajectory>(std::move(points), speed, true, 0.0, duration, name)});
  return b;
}
}  // namespace

BuiltinScene make_demo_scene(double duration) {
  BuiltinScene s{"demo", World(), static_rig(duration), duration};
  s.world.set_room(Vec3(kRoomX, kRoomY, kRoomZ), 0.6f);
  s.world.add_static(
      "table",
      [] {
        Mesh m;
        m.append(make_table(Vec3(1.8, 0.75, 0.04), 0.74),
                 make_pose(Vec3(2.0, -1.5, 0), 0, 0, 30 * kDegToRad));
        return m;
      }(),
      0.5f);
  s.world.add_static(
      "pillar",
      [] {
        Mesh m;
        m.append(make_box(Vec3(0.6, 0.6, 1.6)), make_pose(Vec3(-2.0, -2.0, 0.8)));
        return m;
      }(),
      0.4f);
  s.world.add_static(
      "box-1",
      [] {
        Mesh m;
        m.append(make_box(Vec3(0.8, 0.5, 0.6)), make_pose(Vec3(-3.0, 1.0, 0.3)));
        return m;
      }(),
      0.5f);
  s.world.add_static(
      "box-2",
      [] {
        Mesh m;
        m.append(make_box(Vec3(0.5, 0.5, 1.2)), make_pose(Vec3(3.5, 3.0, 0.6)));
        return m;
      }(),
      0.5f);
  s.world.add_body(
      moving_box("mover", Vec3(0.5, 0.5, 1.0), {Vec3(-3, 2.5, 0.5), Vec3(3, 2.5, 0.5)}, 1.5, duration));
  return s;
}

BuiltinScene make_bench_scene(int obstacles, int movers, uint64_t seed, double duration) {
  if (obstacles < 0 || obstacles > 64)
    throw std::invalid_argument(fmt::format("--obstacles {}: allowed 0 .. 64", obstacles));
  if (movers < 0 || movers > 16)
    throw std::invalid_argument(fmt::format("--movers {}: allowed 0 .. 16", movers));
  BuiltinScene s{"bench", World(), static_rig(duration), duration};
  s.world.set_room(Vec3(kRoomX, kRoomY, kRoomZ), 0.6f);
  Rng rng(seed, 0);
  // An 8 x 8 grid of 1.1 m cells, the 4 centre cells left free for the sensor; one obstacle per
  // cell, jittered within it.
  int placed = 0;
  for (int cell = 0; cell < 64 && placed < obstacles; ++cell) {
    const int ix = (cell * 37) % 64 % 8, iy = (cell * 37) % 64 / 8;  // spread the cells out
    if ((ix == 3 || ix == 4) && (iy == 3 || iy == 4)) continue;
    const Vec3 c((ix - 3.5) * 1.1 + rng.uniform(-0.1, 0.1), (iy - 3.5) * 1.1 + rng.uniform(-0.1, 0.1), 0);
    const double yaw = rng.uniform(0, M_PI);
    Mesh m;
    switch (placed % 3) {
      case 0:
        m.append(make_table(Vec3(1.0, 0.6, 0.04), 0.74), make_pose(c, 0, 0, yaw));
        break;
      case 1: {
        const double h = rng.uniform(1.0, 2.0);
        m.append(make_box(Vec3(0.6, 0.6, h)), make_pose(c + Vec3(0, 0, h / 2), 0, 0, yaw));
        break;
      }
      default:
        m.append(make_cylinder(0.25, 1.2, 16), make_pose(c + Vec3(0, 0, 0.6)));
    }
    s.world.add_static(fmt::format("obstacle-{}", placed), m, 0.5f);
    ++placed;
  }
  for (int k = 0; k < movers; ++k) {
    const double y = -4.0 + 8.0 * (k + 0.5) / std::max(movers, 1);
    s.world.add_body(moving_box(fmt::format("mover-{}", k), Vec3(0.4, 0.4, 1.7),
                                {Vec3(-4.5, y, 0.85), Vec3(4.5, -y, 0.85)},
                                1.0 + 4.0 * k / std::max(1, movers - 1), duration));
  }
  return s;
}

}  // namespace storm::sim
