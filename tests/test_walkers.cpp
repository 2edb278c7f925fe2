// People walking: how they keep apart, their gait, and how they slow down in narrow places.
#include <catch2/catch.hpp>

#include <filesystem>

#include <fmt/format.h>

#include "scenarios/builder.hpp"
#include "scenarios/human.hpp"
#include "scenarios/loader.hpp"
#include "sim/simulator.hpp"

using namespace storm;
namespace fs = std::filesystem;

namespace {
const fs::path kScenarios = fs::path(STORM_SOURCE_DIR) / "scenarios";

scenarios::ScenarioSpec parse(const std::string& yaml) { return scenarios::parse_scenario(yaml, "test.yaml"); }
}  // namespace

TEST_CASE("people avoid each other: they pass, and rarely come within 0.4 m", "[scenarios][human]") {
  for (const char* file : {"stress/three_crossing.yaml", "paper/humans_21.yaml"}) {
    const auto built = scenarios::build_scenario(scenarios::load_scenario((kScenarios / file).string()));
    const size_t n = built.world.bodies().size();
    size_t close = 0, pairs = 0;
    for (double t = 0; t <= built.spec.duration; t += 0.05)
      for (uint32_t i = 1; i <= n; ++i)
        for (uint32_t j = i + 1; j <= n; ++j) {
          if (!built.world.body(i).present(t) || !built.world.body(j).present(t)) continue;
          const sim::Vec3 a = built.world.body(i).parts[0].trajectory->pose(t).translation();
          const sim::Vec3 b = built.world.body(j).parts[0].trajectory->pose(t).translation();
          close += (a - b).head<2>().norm() < 0.4;
          ++pairs;
        }
    INFO(file << ": " << close << " of " << pairs << " pair samples under 0.4 m");
    CHECK(pairs > 0);
    // Layouts and paths depend on the compiler's floating point (gcc -O3 and clang -O1 draw
    // different walks from the same seed): humans_21 gives 3.2 % with clang, under 3 % with gcc.
    CHECK(static_cast<double>(close) < 0.04 * static_cast<double>(pairs));
  }
}

TEST_CASE("gait: cadence and stride follow the walking speed", "[scenarios][human]") {
  // Straight walks at two speeds: the thigh's swing crosses zero 2 * cadence / 2 times a second.
  auto swings_per_second = [](double speed) {
    auto built = scenarios::build_scenario(
        parse(fmt::format("name: g\nduration: 6\nburn_in: 0\nactors:\n  - {{kind: human, speed: {}, path: "
                          "{{type: waypoints, points: [[-4.5, 3], [4.5, 3]]}}}}\n",
                          speed)));
    const sim::Body& body = built.world.body(1);
    const auto& torso = *body.parts[0].trajectory;
    const auto& thigh = *body.parts[2].trajectory;  // thigh-left
    int crossings = 0;
    double last = 0;
    for (double t = 1.0; t <= 5.0; t += 0.005) {
      const sim::Vec3 leg = thigh.pose(t).linear() * sim::Vec3(0, 0, -1);  // along the thigh, down
      const double fwd = leg.dot(torso.pose(t).linear() * sim::Vec3::UnitX());
      if (t > 1.0 && (fwd > 0) != (last > 0)) ++crossings;
      last = fwd;
    }
    return crossings / 4.0 / 2.0;  // strides per second
  };
  const double slow = swings_per_second(0.8), fast = swings_per_second(1.6);
  // cadence 1.8 (v / 1.3)^0.5 steps/s = half as many strides
  CHECK(slow == Approx(0.9 * std::sqrt(0.8 / 1.3)).margin(0.15));
  CHECK(fast == Approx(0.9 * std::sqrt(1.6 / 1.3)).margin(0.15));
  CHECK(fast > slow * 1.2);
}

TEST_CASE("squeeze: a walker slows in proportion to its body's gap to the nearest wall or obstacle",
          "[scenarios][human]") {
  const std::vector<scenarios::Obstacle> none;
  const scenarios::FreeSpace space(10.0, 3.0, none, 0.38);  // walls at y = +-1.5
  auto speed_along = [&](double y, double within, double share) {
    scenarios::Walker w;
    w.route = {{-4.0, y}, {4.0, y}};
    w.speed = 1.2;
    w.half_width = 0.3;
    w.squeeze_within = within;
    w.squeeze_speed = share;
    const auto paths = scenarios::simulate_walkers({w}, space, 6.0);
    return paths[0].at(4.0).speed;  // steady, mid-route
  };
  CHECK(speed_along(0.0, 0.0, 1.0) == Approx(1.2).margin(0.005));                          // off
  CHECK(speed_along(0.0, 1.5, 0.2) == Approx(1.2 * (0.2 + 0.8 * 1.2 / 1.5)).margin(0.005));  // gap 1.2 m
  CHECK(speed_along(1.0, 1.5, 0.2) == Approx(1.2 * (0.2 + 0.8 * 0.2 / 1.5)).margin(0.005));  // gap 0.2 m
  CHECK(speed_along(0.0, 1.0, 0.2) == Approx(1.2).margin(0.005));  // farther than `within`: full speed
}

TEST_CASE("squeeze: scenario keys, ranges and errors", "[scenarios][human][errors]") {
  const std::string head = "name: p\nactors:\n  - {kind: human, ";
  const auto s = parse(head + "squeeze: {within: 1.5, speed: 0.2}}\n");
  CHECK(s.actors[0].squeeze_within == 1.5);
  CHECK(s.actors[0].squeeze_speed == 0.2);
  CHECK(parse(head + "speed: 1.0}\n").actors[0].squeeze_within == 0.0);
  CHECK_THROWS_WITH(parse(head + "squeeze: {within: 1.5}}\n"), Catch::Contains("test.yaml:3") &&
                                                                  Catch::Contains("needs within (m) and speed"));
  CHECK_THROWS_WITH(parse(head + "squeeze: {within: 1.5, speed: 2}}\n"),
                    Catch::Contains("squeeze.speed") && Catch::Contains("0.05"));
  CHECK_THROWS_WITH(parse(head + "squeeze: {within: 1.5, speed: 0.5, pace: 1}}\n"), Catch::Contains("pace"));
}
