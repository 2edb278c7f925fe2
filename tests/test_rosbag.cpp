// ROS 1 bags with the real parts (librosbag): a simulated run written as a bag replays into the
// very frames the live run fed the detectors and scores the same; bags of other writers and
// damaged bags (tests/ros/ has the node test and the python3-rosbag bags).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "harness/run.hpp"
#include "harness/source.hpp"
#include "ros/bag_source.hpp"
#include "run_helpers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::harness;

namespace {
const std::string kSrc = STORM_SOURCE_DIR;

std::filesystem::path simulated_bag(const std::string& scenario, double seconds, const std::string& name,
                                    const std::string& extra = "") {
  const auto dir = test::temp_dir(name);
  const auto [rc, out] = test::shell("simulate " + kSrc + "/scenarios/" + scenario + ".yaml --quiet --seconds " +
                                     std::to_string(seconds) + " --format rosbag " + extra + " --out " + dir.string());
  INFO(out);
  REQUIRE(rc == 0);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".bag") return e.path();
  FAIL("no bag in " << dir);
  return {};
}
}  // namespace

TEST_CASE("rosbag: a simulated bag replays into the frames the live run fed the detectors", "[ros][replay]") {
  for (const char* scenario : {"ci/human_04_short", "platform/slow_est"}) {
    for (const char* extra : {"", "--livox-custom"}) {
      INFO(scenario << " " << extra);
      const auto bag = simulated_bag(scenario, 3, std::string("rosbag-frames-") + (*extra ? "custom" : "pc2"), extra);
      SourceInfo live_info, bag_info;
      auto live = simulated_source(kSrc + "/scenarios/" + scenario + ".yaml", std::nullopt, 3, live_info);
      std::string summary;
      auto replay = rosio::bag_source({bag}, {}, bag_info, summary);
      REQUIRE(replay->frames() == live->frames());
      REQUIRE(replay->has_truth());
      for (uint64_t k = 0; k < live->frames(); ++k) {
        const auto a = live->get(k), b = replay->get(k);
        INFO("frame " << k);
        CHECK(b.frame.stamp == Approx(a.frame.stamp).margin(1e-9));
        CHECK(b.frame.t_start == Approx(a.frame.t_start).margin(1e-9));  // ROS time is whole ns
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
        CHECK(di <= (*extra ? 0.5 : 0.0));  // CustomMsg's reflectivity is a uint8
        CHECK((b.frame.T_world_sensor.matrix() - a.frame.T_world_sensor.matrix()).norm() < 1e-9);  // nm, via quaternions
        CHECK((b.frame.v_body - a.frame.v_body).norm() < 1e-9);
        CHECK(b.truth.size() == a.truth.size());
      }
    }
  }
}
