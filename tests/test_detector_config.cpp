// Detector configurations from YAML.
#include <catch2/catch.hpp>

#include "harness/detector_config.hpp"
#include "scenarios/loader.hpp"

using namespace storm;

TEST_CASE("detector config: defaults per variant, overrides, errors with file:line", "[detector][config]") {
  const auto dyn = harness::parse_detector_config("", "c.yaml", "dynablox");
  CHECK(dyn.dynablox.ever_free.burn_in_period == 5);  // Dynablox's default.yaml
  CHECK(dyn.dynablox.ever_free.counter_to_reset == 150);
  CHECK(dyn.dynablox.clustering.min_cluster_size == 20);
  CHECK(dyn.dynablox.tsdf.voxel_size == 0.2);  // the paper's grid
  const auto dyn2 = harness::parse_detector_config(
      "dynablox:\n  ever_free: {burn_in_period: 8}\n  clustering:\n    min_cluster_size: 10\n", "c.yaml", "dynablox");
  CHECK(dyn2.dynablox.ever_free.burn_in_period == 8);
  CHECK(dyn2.dynablox.ever_free.temporal_buffer == 2);  // untouched
  CHECK(dyn2.dynablox.clustering.min_cluster_size == 10);
  CHECK_THROWS_WITH(harness::parse_detector_config("dynablox:\n  mos: {tau_u: 1}\n", "c.yaml", "dynablox"),
                    Catch::Contains("c.yaml:2: unknown key 'mos' in dynablox"));
  CHECK_THROWS_WITH(
      harness::parse_detector_config("dynablox:\n  ever_free: {neighbor_connectivity: 10}\n", "c.yaml", "dynablox"),
      Catch::Contains("c.yaml:2: dynablox: ever_free.neighbor_connectivity = 10: allowed 6, 18, 26"));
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
  // Values that contradict each other are named at their section's line too.
  CHECK_THROWS_WITH(
      harness::parse_detector_config("storm-ng:\n  grow: true\n  mos:\n    z_min: 2.0\n    z_max: 1.0\n", "c.yaml", "storm-ng"),
      Catch::Contains("c.yaml:4: storm-ng.mos: ") && Catch::Contains("z_max"));
  // GridNet's floor: the recording's world z of the floor (0 unless given).
  CHECK(harness::parse_detector_config("", "c.yaml", "storm").gridnet.floor == 0.0);
  CHECK(harness::parse_detector_config("storm:\n  gridnet: {floor: -0.5}\n", "c.yaml", "storm").gridnet.floor == -0.5);
  CHECK_THROWS_WITH(harness::parse_detector_config("storm:\n  gridnet: {floor: low}\n", "c.yaml", "storm"),
                    Catch::Contains("c.yaml:2: storm.gridnet.floor = 'low': expected a number"));
  // and the lowest point it takes, above the floor: 0.1, the floor's returns left out.
  CHECK(harness::parse_detector_config("", "c.yaml", "storm").gridnet.z_min == 0.1);
  CHECK(harness::parse_detector_config("storm:\n  gridnet: {z_min: -0.5}\n", "c.yaml", "storm").gridnet.z_min == -0.5);
  CHECK_THROWS_WITH(harness::parse_detector_config("storm:\n  gridnet: {z_min: 3}\n", "c.yaml", "storm"),
                    Catch::Contains("storm.gridnet.z_min = 3"));
  // The two readings of the paper's text that were measured and not shipped (detector/README.md).
  const auto both = harness::parse_detector_config(
      "storm-ng:\n  cluster: {nn_subtract: true}\n  tracker: {report_coasting: true}\n", "c.yaml", "storm-ng");
  CHECK(both.cluster.nn_subtract);
  CHECK(both.tracker.report_coasting);
  CHECK_FALSE(harness::parse_detector_config("", "c.yaml", "storm-ng").cluster.nn_subtract);
  CHECK_FALSE(harness::parse_detector_config("", "c.yaml", "storm-ng").tracker.report_coasting);
  CHECK_THROWS_WITH(harness::parse_detector_config("storm-ng:\n  tracker: {report_coasting: 2}\n", "c.yaml", "storm-ng"),
                    Catch::Contains("c.yaml:2: storm-ng.tracker.report_coasting"));
  // The shipped example loads for every detector.
  for (const auto& name : detector::available_detectors())
    CHECK_NOTHROW(harness::load_detector_config(
        std::string(STORM_SOURCE_DIR) + "/detector/configs/example.yaml", name));
}

TEST_CASE("detector config: lvdot's section has the original's keys", "[detector][config][lvdot]") {
  const auto ex = harness::load_detector_config(
      std::string(STORM_SOURCE_DIR) + "/detector/configs/example.yaml", "lvdot-nc");
  const detector::lvdot::Config def;
  CHECK(ex.lvdot.lidar_DBSCAN_epsilon == def.lidar_DBSCAN_epsilon);  // the example lists the defaults
  CHECK(ex.lvdot.feature_weight == def.feature_weight);
  CHECK(ex.lvdot.kalman_filter_param == def.kalman_filter_param);
  CHECK(ex.lvdot.body_to_lidar == def.body_to_lidar);
  CHECK(ex.lvdot.dynamic_consistency_threshold == 15);  // detector_param.yaml's values
  CHECK(ex.lvdot.gaussian_downsample_rate == 6);
  const auto c = harness::parse_detector_config(
      "lvdot:\n  lvdot: {frame_skip: 8, ground_height: 0.1, max_object_size: [2, 2, 2.5], random_seed: 7}\n",
      "c.yaml", "lvdot");
  CHECK(c.lvdot.frame_skip == 8);
  CHECK(c.lvdot.ground_height == 0.1);
  CHECK(c.lvdot.max_object_size[2] == 2.5);
  CHECK(c.lvdot.random_seed == 7u);
  CHECK_THROWS_WITH(harness::parse_detector_config("lvdot-nc:\n  mos: {tau_u: 1}\n", "c.yaml", "lvdot-nc"),
                    Catch::Contains("c.yaml:2: unknown key 'mos' in lvdot-nc"));
  CHECK_THROWS_WITH(harness::parse_detector_config("lvdot-nc:\n  lvdot:\n    frame_skp: 3\n", "c.yaml", "lvdot-nc"),
                    Catch::Contains("did you mean 'frame_skip'?"));
  CHECK_THROWS_WITH(
      harness::parse_detector_config("lvdot-nc:\n  lvdot:\n    roof_height: 0.1\n", "c.yaml", "lvdot-nc"),
      Catch::Contains("c.yaml:3: lvdot.roof_height = 0.1: allowed above ground_height"));
  CHECK_THROWS_WITH(
      harness::parse_detector_config("lvdot-nc:\n  lvdot:\n    feature_weight: [1, 2]\n", "c.yaml", "lvdot-nc"),
      Catch::Contains("c.yaml:3: lvdot-nc.lvdot.feature_weight must be a list of 9 numbers"));
  CHECK_THROWS_WITH(
      harness::parse_detector_config("lvdot-nc:\n  lvdot:\n    depth_skip_pixel: 0\n", "c.yaml", "lvdot-nc"),
      Catch::Contains("c.yaml:3: lvdot-nc.lvdot.depth_skip_pixel = 0: allowed 1 .. 64"));
}

TEST_CASE("detector config: the moving-platform rules of the MOS", "[detector][config]") {
  const detector::MosConfig def;
  CHECK(def.observed_neighbours);
  CHECK(def.blocked_keeps_occupied);
  CHECK(def.edge_guard_deg == 3.0);
  const auto c = harness::parse_detector_config(
      "storm-ng:\n  mos: {observed_neighbours: false, blocked_keeps_occupied: false, edge_guard: 0, fov_min: -10}\n",
      "c.yaml", "storm-ng");
  CHECK_FALSE(c.mos.observed_neighbours);
  CHECK_FALSE(c.mos.blocked_keeps_occupied);
  CHECK(c.mos.edge_guard_deg == 0.0);
  CHECK(c.mos.fov_min_deg == -10.0);
  CHECK_THROWS_WITH(harness::parse_detector_config("storm-ng:\n  mos: {edge_guard: 30}\n", "c.yaml", "storm-ng"),
                    Catch::Contains("c.yaml:2: storm-ng.mos.edge_guard = 30") && Catch::Contains("0 .. 20"));
  CHECK_THROWS_WITH(
      harness::parse_detector_config("storm-ng:\n  mos: {fov_min: 60, fov_max: 52}\n", "c.yaml", "storm-ng"),
      Catch::Contains("fov_min") && Catch::Contains("fov_max"));
}
