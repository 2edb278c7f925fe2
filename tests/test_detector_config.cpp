// Detector configurations from YAML.
#include <catch2/catch.hpp>

#include "harness/detector_config.hpp"
#include "scenarios/loader.hpp"

using namespace storm;

TEST_CASE("detector config: defaults per variant, overrides, errors with file:line", "[detector][config]") {
  const auto dyn = harness::parse_detector_config("", "c.yaml", "dynablox");
  CHECK(dyn.mos.tau_u == 0.5);  // Dynablox's 5 frames
  CHECK(dyn.cluster.min_points == 20);
  const auto ng = harness::parse_detector_config(
      "storm-ng:\n  mos: {tau_u: 2.5}\n  cluster:\n    min_points: 7\n", "c.yaml", "storm-ng");
  CHECK(ng.mos.tau_u == 2.5);
  CHECK(ng.mos.tau_o == 0.5);  // untouched
  CHECK(ng.cluster.min_points == 7);
  // A section for another detector leaves this one at its defaults.
  CHECK(harness::parse_detector_config("dynablox: {grow: false}\n", "c.yaml", "storm-ng").grow);
  CHECK_THROWS_WITH(
      harness::parse_detector_config("storm-ng:\n  mos:\n    tau_uu: 1\n", "c.yaml", "storm-ng"),
      Catch::Contains("c.yaml:3: unknown key 'tau_uu' in storm-ng.mos (did you mean 'tau_u'?)"));
  CHECK_THROWS_WITH(harness::parse_detector_config("stormng: {}\n", "c.yaml", "storm-ng"),
                    Catch::Contains("c.yaml:1: unknown key 'stormng'"));
  CHECK_THROWS_WITH(
      harness::parse_detector_config("storm-ng:\n  tracker: {gate: -1}\n", "c.yaml", "storm-ng"),
      Catch::Contains("storm-ng.tracker.gate = -1"));
  CHECK_THROWS_WITH(harness::parse_detector_config("storm-ng:\n  mos: {tau_u: fast}\n", "c.yaml", "storm-ng"),
                    Catch::Contains("c.yaml:2: storm-ng.mos.tau_u = 'fast': expected a number"));
  // The shipped example loads for every detector.
  for (const auto& name : detector::available_detectors())
    CHECK_NOTHROW(harness::load_detector_config(
        std::string(STORM_SOURCE_DIR) + "/detector/configs/example.yaml", name));
}
