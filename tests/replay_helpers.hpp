#pragma once
// A recording written by storm simulate (ROS 1 bag, ROS 2 MCAP) replayed against the live run of
// the same scenario: the very frames the detectors were fed (tests/test_rosbag.cpp, test_rosbag2.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "harness/source.hpp"
#include "sim_helpers.hpp"

namespace storm::test {

/// `storm simulate scenarios/SCENARIO.yaml --seconds S --format FORMAT EXTRA` into a fresh temp
/// folder `name`: the one file it wrote with extension `ext` (".bag", ".mcap").
inline std::filesystem::path simulated_recording(const std::string& scenario, double seconds, const std::string& name,
                                                 const std::string& format, const std::string& ext,
                                                 const std::string& extra = "") {
  const auto dir = temp_dir(name);
  const auto [rc, out] = shell("simulate " + std::string(STORM_SOURCE_DIR) + "/scenarios/" + scenario +
                               ".yaml --quiet --seconds " + std::to_string(seconds) + " --format " + format + " " +
                               extra + " --out " + dir.string());
  INFO(out);
  REQUIRE(rc == 0);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ext) return e.path();
  FAIL("no " << ext << " in " << dir);
  return {};
}

/// Points identical, stamps within 1 ns (ROS time is whole ns), poses within 1 nm, the same truth;
/// `byte_intensity`: the recording keeps intensity as a uint8 (CustomMsg's reflectivity).
inline void check_replayed_frames(harness::FrameSource& live, harness::FrameSource& replay, bool byte_intensity) {
  REQUIRE(replay.frames() == live.frames());
  REQUIRE(replay.has_truth());
  for (uint64_t k = 0; k < live.frames(); ++k) {
    const auto a = live.get(k), b = replay.get(k);
    INFO("frame " << k);
    CHECK(b.frame.stamp == Approx(a.frame.stamp).margin(1e-9));
    CHECK(b.frame.t_start == Approx(a.frame.t_start).margin(1e-9));
    REQUIRE(b.frame.points.size() == a.frame.points.size());
    double dt = 0, dxyz = 0, di = 0;
    for (size_t i = 0; i < a.frame.points.size(); ++i) {
      const auto &p = a.frame.points[i], &q = b.frame.points[i];
      dt = std::max(dt, double(std::abs(p.t - q.t)));
      dxyz = std::max({dxyz, double(std::abs(p.x - q.x)), double(std::abs(p.y - q.y)), double(std::abs(p.z - q.z))});
      di = std::max(di, double(std::abs(p.intensity - q.intensity)));
    }
    CHECK(dxyz == 0);
    CHECK(dt < 2e-9);
    CHECK(di <= (byte_intensity ? 0.5 : 0.0));
    CHECK((b.frame.T_world_sensor.matrix() - a.frame.T_world_sensor.matrix()).norm() < 1e-9);  // nm, via quaternions
    CHECK((b.frame.v_body - a.frame.v_body).norm() < 1e-9);
    CHECK(b.truth.size() == a.truth.size());
  }
}

}  // namespace storm::test
