#include "harness/detector_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "scenarios/loader.hpp"
#include "scenarios/yaml_reader.hpp"

namespace storm::harness {

using scenarios::detail::Reader;

namespace {

// Values that contradict each other (z_min above z_max, ...) are checked by the section's
// validate(): named at the section's line.
template <typename Section>
void validated(const Reader& r, const YAML::Node& at, const Section& section, const std::string& where) {
  try {
    section.validate();
  } catch (const std::invalid_argument& e) {
    r.fail_at(at, fmt::format("{}: {}", where, e.what()));
  }
}

// lvdot-nc, lvdot, lvdot-lidar: one section, lvdot, with the original's own keys
// (detector/lvdot/config.hpp), so the detector keys of a detector_param.yaml carry over.
void parse_lvdot(const Reader& r, const YAML::Node& sec, const std::string& w, detector::DetectorConfig& c) {
  r.only_keys(sec, {"lvdot"}, w);
  const auto m = Reader::get(sec, "lvdot");
  if (!m) return;
  const std::string p = w + ".lvdot";
  r.only_keys(m,
              {"time_step", "body_to_lidar", "depth_scale_factor", "depth_min_value", "depth_max_value",
               "depth_filter_margin", "depth_skip_pixel", "ground_height", "roof_height", "voxel_occupied_thresh",
               "dbscan_min_points_cluster", "dbscan_search_range_epsilon", "lidar_DBSCAN_min_points",
               "lidar_DBSCAN_epsilon", "downsample_threshold", "gaussian_downsample_rate",
               "filtering_BBox_IOU_threshold", "max_match_range", "max_size_diff_range", "feature_weight",
               "history_size", "fix_size_history_threshold", "fix_size_dimension_threshold", "kalman_filter_param",
               "kalman_filter_averaging_frames", "frame_skip", "dynamic_velocity_threshold",
               "dynamic_voting_threshold", "frames_force_dynamic", "frames_force_dynamic_check_range",
               "dynamic_consistency_threshold", "target_constrain_size", "target_object_size", "max_object_size",
               "random_seed", "ticks", "visualisation_reseeds_rand"},
              p);
  auto& o = c.lvdot;
  const auto num = [&](const char* key, double& v, double lo, double hi, const char* unit, bool open_lo) {
    v = r.number(m, key, p + "." + key, v, lo, hi, unit, open_lo);
  };
  const auto integer = [&](const char* key, auto& v, int64_t lo, int64_t hi) {
    if (const auto n = Reader::get(m, key))
      v = static_cast<std::remove_reference_t<decltype(v)>>(r.integer(n, p + "." + key, lo, hi));
  };
  const auto list = [&](const char* key, auto& v, double lo, double hi, const char* unit) {
    if (const auto n = Reader::get(m, key)) v = r.vec<std::tuple_size_v<std::remove_reference_t<decltype(v)>>>(n, p + "." + key, lo, hi, unit);
  };
  num("time_step", o.time_step, 0.0, 1.0, "s", true);
  list("body_to_lidar", o.body_to_lidar, -100.0, 100.0, "a row-major 4 x 4 transform");
  num("depth_scale_factor", o.depth_scale_factor, 0.0, 1e6, "units per m", true);
  num("depth_min_value", o.depth_min_value, 0.0, 60.0, "m", false);
  num("depth_max_value", o.depth_max_value, 0.0, 60.0, "m", true);
  integer("depth_filter_margin", o.depth_filter_margin, 0, 1000);
  integer("depth_skip_pixel", o.depth_skip_pixel, 1, 64);
  num("ground_height", o.ground_height, -100.0, 100.0, "m", false);
  num("roof_height", o.roof_height, -100.0, 100.0, "m", false);
  integer("voxel_occupied_thresh", o.voxel_occupied_thresh, 1, 100000);
  integer("dbscan_min_points_cluster", o.dbscan_min_points_cluster, 1, 100000);
  num("dbscan_search_range_epsilon", o.dbscan_search_range_epsilon, 0.0, 4.0, "m^2, a squared distance", true);
  integer("lidar_DBSCAN_min_points", o.lidar_DBSCAN_min_points, 1, 100000);
  num("lidar_DBSCAN_epsilon", o.lidar_DBSCAN_epsilon, 0.0, 4.0, "m^2, a squared distance", true);
  integer("downsample_threshold", o.downsample_threshold, 1, 10000000);
  integer("gaussian_downsample_rate", o.gaussian_downsample_rate, 1, 1000);
  num("filtering_BBox_IOU_threshold", o.filtering_BBox_IOU_threshold, 0.0, 0.999, "", false);
  num("max_match_range", o.max_match_range, 0.0, 100.0, "m", true);
  num("max_size_diff_range", o.max_size_diff_range, 0.0, 100.0, "m", true);
  list("feature_weight", o.feature_weight, 0.0, 1000.0, "weights of 3 position, 3 size, 3 cloud-centre entries");
  integer("history_size", o.history_size, 2, 10000);
  integer("fix_size_history_threshold", o.fix_size_history_threshold, 2, 10000);
  num("fix_size_dimension_threshold", o.fix_size_dimension_threshold, 0.0, 100.0, "", false);
  list("kalman_filter_param", o.kalman_filter_param, 1e-12, 1e6, "P0, Q pos / vel / acc, R pos / vel / acc");
  integer("kalman_filter_averaging_frames", o.kalman_filter_averaging_frames, 1, 10000);
  integer("frame_skip", o.frame_skip, 1, 10000);
  num("dynamic_velocity_threshold", o.dynamic_velocity_threshold, 0.0, 100.0, "m/s", false);
  num("dynamic_voting_threshold", o.dynamic_voting_threshold, 0.0, 1.0, "", false);
  integer("frames_force_dynamic", o.frames_force_dynamic, 0, 10000);
  integer("frames_force_dynamic_check_range", o.frames_force_dynamic_check_range, 1, 10000);
  integer("dynamic_consistency_threshold", o.dynamic_consistency_threshold, 1, 10000);
  if (const auto n = Reader::get(m, "target_constrain_size")) o.target_constrain_size = r.boolean(n, p + ".target_constrain_size");
  list("target_object_size", o.target_object_size, 0.0, 100.0, "m: x, y, z widths");
  list("max_object_size", o.max_object_size, 0.0, 100.0, "m: x, y, z widths");
  integer("random_seed", o.random_seed, 0, 4294967295);
  integer("ticks", o.ticks, 0, 100);
  if (const auto n = Reader::get(m, "visualisation_reseeds_rand"))
    o.visualisation_reseeds_rand = r.boolean(n, p + ".visualisation_reseeds_rand");
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    r.fail_at(m, e.what());
  }
}

// dynablox: the original's own names (detector/dynablox/config.hpp).
void parse_dynablox(const Reader& r, const YAML::Node& sec, const std::string& w, detector::DetectorConfig& c) {
  r.only_keys(sec, {"tsdf", "ever_free", "clustering", "tracking"}, w);
  auto& o = c.dynablox;
  const auto num = [&](const YAML::Node& m, const std::string& p, const char* key, double& v, double lo, double hi,
                       const char* unit, bool open_lo) {
    v = r.number(m, key, p + "." + key, v, lo, hi, unit, open_lo);
  };
  const auto integer = [&](const YAML::Node& m, const std::string& p, const char* key, int& v, int64_t lo,
                           int64_t hi) {
    if (const auto n = Reader::get(m, key)) v = static_cast<int>(r.integer(n, p + "." + key, lo, hi));
  };
  const auto flag = [&](const YAML::Node& m, const std::string& p, const char* key, bool& v) {
    if (const auto n = Reader::get(m, key)) v = r.boolean(n, p + "." + key);
  };
  if (const auto m = Reader::get(sec, "tsdf")) {
    const std::string p = w + ".tsdf";
    r.only_keys(m,
                {"voxel_size", "voxels_per_side", "truncation_distance", "max_weight", "min_ray_length",
                 "max_ray_length", "use_weight_dropoff", "horizontal_resolution", "vertical_resolution",
                 "vertical_fov"},
                p);
    auto& t = o.tsdf;
    num(m, p, "voxel_size", t.voxel_size, 0.02, 2.0, "m", false);
    integer(m, p, "voxels_per_side", t.voxels_per_side, 2, 64);
    num(m, p, "truncation_distance", t.truncation_distance, 0.0, 10.0, "m", true);
    num(m, p, "max_weight", t.max_weight, 0.0, 1e9, "", true);
    num(m, p, "min_ray_length", t.min_ray_length, 0.0, 1000.0, "m", false);
    num(m, p, "max_ray_length", t.max_ray_length, 0.0, 1000.0, "m", true);
    flag(m, p, "use_weight_dropoff", t.use_weight_dropoff);
    integer(m, p, "horizontal_resolution", t.horizontal_resolution, 4, 100000);
    integer(m, p, "vertical_resolution", t.vertical_resolution, 2, 100000);
    num(m, p, "vertical_fov", t.vertical_fov, 0.0, 180.0, "deg", true);
  }
  if (const auto m = Reader::get(sec, "ever_free")) {
    const std::string p = w + ".ever_free";
    r.only_keys(m,
                {"counter_to_reset", "temporal_buffer", "burn_in_period", "tsdf_occupancy_threshold",
                 "neighbor_connectivity"},
                p);
    auto& e = o.ever_free;
    integer(m, p, "counter_to_reset", e.counter_to_reset, 1, 1000000);
    integer(m, p, "temporal_buffer", e.temporal_buffer, 0, 1000000);
    integer(m, p, "burn_in_period", e.burn_in_period, 0, 1000000);
    num(m, p, "tsdf_occupancy_threshold", e.tsdf_occupancy_threshold, -10.0, 10.0, "m", false);
    integer(m, p, "neighbor_connectivity", e.neighbor_connectivity, 6, 26);
  }
  if (const auto m = Reader::get(sec, "clustering")) {
    const std::string p = w + ".clustering";
    r.only_keys(m,
                {"min_cluster_size", "max_cluster_size", "min_extent", "max_extent", "grow_clusters_twice",
                 "min_cluster_separation", "check_cluster_separation_exact", "neighbor_connectivity"},
                p);
    auto& k = o.clustering;
    integer(m, p, "min_cluster_size", k.min_cluster_size, 0, 100000000);
    integer(m, p, "max_cluster_size", k.max_cluster_size, 1, 100000000);
    num(m, p, "min_extent", k.min_extent, 0.0, 1e9, "m", false);
    num(m, p, "max_extent", k.max_extent, 0.0, 1e9, "m", true);
    flag(m, p, "grow_clusters_twice", k.grow_clusters_twice);
    num(m, p, "min_cluster_separation", k.min_cluster_separation, 0.0, 10.0, "m", false);
    flag(m, p, "check_cluster_separation_exact", k.check_cluster_separation_exact);
    integer(m, p, "neighbor_connectivity", k.neighbor_connectivity, 6, 26);
  }
  if (const auto m = Reader::get(sec, "tracking")) {
    const std::string p = w + ".tracking";
    r.only_keys(m, {"min_track_duration", "max_tracking_distance"}, p);
    integer(m, p, "min_track_duration", o.tracking.min_track_duration, 0, 1000000);
    num(m, p, "max_tracking_distance", o.tracking.max_tracking_distance, 0.0, 100.0, "m", false);
  }
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    r.fail_at(sec, fmt::format("{}: {}", w, e.what()));
  }
}

// storm.gridnet: the model (relative to the working folder, else to the config file) and fusion.
void parse_gridnet(const Reader& r, const YAML::Node& m, const std::string& w, const std::string& file,
                   detector::DetectorConfig& c) {
  const std::string p = w + ".gridnet";
  r.only_keys(m, {"model", "threshold", "min_cells", "threads", "cpu", "peak_radius", "floor", "z_min"}, p);
  auto& o = c.gridnet;
  if (const auto n = Reader::get(m, "model")) {
    o.model = r.string(n, p + ".model");
    if (std::filesystem::path(o.model).is_relative() && !std::filesystem::exists(o.model)) {
      const auto beside =
          std::filesystem::path(file).parent_path() / o.model;  // relative to the config file
      if (std::filesystem::exists(beside)) o.model = beside.string();
    }
  }
  o.threshold = r.number(m, "threshold", p + ".threshold", o.threshold, 0.0, 1.0, "", true);
  if (const auto n = Reader::get(m, "min_cells"))
    o.min_cells = static_cast<int>(r.integer(n, p + ".min_cells", 1, 10000));
  o.peak_radius = r.number(m, "peak_radius", p + ".peak_radius", o.peak_radius, 0.0, 5.0, "m");
  o.floor = r.number(m, "floor", p + ".floor", o.floor, -100.0, 100.0, "m");
  o.z_min = r.number(m, "z_min", p + ".z_min", o.z_min, -5.0, 2.0, "m");
  if (const auto n = Reader::get(m, "threads"))
    o.threads = static_cast<int>(r.integer(n, p + ".threads", 1, 64));
  if (const auto n = Reader::get(m, "cpu"))  // a core this machine has: checked when the detector is made
    o.cpu = static_cast<int>(r.integer(n, p + ".cpu", -1, 4095));
}

void parse_mos(const Reader& r, const YAML::Node& m, const std::string& w, detector::DetectorConfig& c) {
  const std::string p = w + ".mos";
  r.only_keys(m,
              {"tau_u", "tau_o", "free_margin", "min_range", "max_range", "resolution", "radius", "z_min",
               "z_max", "static_spreads", "observed_neighbours", "blocked_keeps_occupied", "fov_min", "fov_max",
               "edge_guard", "edge_margin", "pose_jump", "pose_jump_yaw", "pose_jump_reanchor"},
              p);
  auto& o = c.mos;
  o.tau_u = r.number(m, "tau_u", p + ".tau_u", o.tau_u, 0.0, 60.0, "s", true);
  o.tau_o = r.number(m, "tau_o", p + ".tau_o", o.tau_o, 0.0, 60.0, "s", true);
  o.free_margin = r.number(m, "free_margin", p + ".free_margin", o.free_margin, 0.0, 2.0, "m");
  o.min_range = r.number(m, "min_range", p + ".min_range", o.min_range, 0.0, 100.0, "m");
  o.max_range = r.number(m, "max_range", p + ".max_range", o.max_range, 0.0, 100.0, "m", true);
  o.grid.resolution = r.number(m, "resolution", p + ".resolution", o.grid.resolution, 0.02, 2.0, "m");
  o.grid.radius = r.number(m, "radius", p + ".radius", o.grid.radius, 0.0, 100.0, "m", true);
  o.grid.z_min = r.number(m, "z_min", p + ".z_min", o.grid.z_min, -100.0, 100.0, "m");
  o.grid.z_max = r.number(m, "z_max", p + ".z_max", o.grid.z_max, -100.0, 100.0, "m");
  if (const auto b = Reader::get(m, "static_spreads"))
    o.static_spreads = r.boolean(b, p + ".static_spreads");
  if (const auto b = Reader::get(m, "observed_neighbours"))
    o.observed_neighbours = r.boolean(b, p + ".observed_neighbours");
  if (const auto b = Reader::get(m, "blocked_keeps_occupied"))
    o.blocked_keeps_occupied = r.boolean(b, p + ".blocked_keeps_occupied");
  o.fov_min_deg = r.number(m, "fov_min", p + ".fov_min", o.fov_min_deg, -90.0, 90.0, "deg");
  o.fov_max_deg = r.number(m, "fov_max", p + ".fov_max", o.fov_max_deg, -90.0, 90.0, "deg");
  o.edge_guard_deg = r.number(m, "edge_guard", p + ".edge_guard", o.edge_guard_deg, 0.0, 20.0, "deg");
  o.edge_margin = r.number(m, "edge_margin", p + ".edge_margin", o.edge_margin, 0.0, 20.0, "m");
  o.pose_jump = r.number(m, "pose_jump", p + ".pose_jump", o.pose_jump, 0.0, 100.0, "m (0: never)");
  o.pose_jump_yaw = r.number(m, "pose_jump_yaw", p + ".pose_jump_yaw", o.pose_jump_yaw, 0.0, 180.0, "deg (0: never)");
  if (const auto b = Reader::get(m, "pose_jump_reanchor")) o.pose_jump_reanchor = r.boolean(b, p + ".pose_jump_reanchor");
  validated(r, m, o, p);
}

void parse_cluster(const Reader& r, const YAML::Node& m, const std::string& w, detector::DetectorConfig& c) {
  const std::string p = w + ".cluster";
  r.only_keys(m, {"voxel", "min_points", "min_density", "nn_radius", "max_touching", "nn_check", "nn_subtract"}, p);
  auto& o = c.cluster;
  o.voxel = r.number(m, "voxel", p + ".voxel", o.voxel, 0.02, 2.0, "m");
  if (const auto n = Reader::get(m, "min_points"))
    o.min_points = static_cast<int>(r.integer(n, p + ".min_points", 1, 100000));
  o.min_density = r.number(m, "min_density", p + ".min_density", o.min_density, 0.0, 1e6, "points/m^3");
  o.nn_radius = r.number(m, "nn_radius", p + ".nn_radius", o.nn_radius, 0.0, 2.0, "m", true);
  o.max_touching = r.number(m, "max_touching", p + ".max_touching", o.max_touching, 0.0, 1.0, "");
  if (const auto b = Reader::get(m, "nn_check")) o.nn_check = r.boolean(b, p + ".nn_check");
  if (const auto b = Reader::get(m, "nn_subtract")) o.nn_subtract = r.boolean(b, p + ".nn_subtract");
  validated(r, m, o, p);
}

void parse_tracker(const Reader& r, const YAML::Node& m, const std::string& w, detector::DetectorConfig& c) {
  const std::string p = w + ".tracker";
  r.only_keys(m,
              {"gate", "confirm_hits", "max_coast", "max_2d_only", "min_speed_2d", "explained_2d", "explain_radius",
               "report_coasting", "sigma_meas", "sigma_accel", "sigma_turn", "sigma_climb"},
              p);
  auto& o = c.tracker;
  o.gate = r.number(m, "gate", p + ".gate", o.gate, 0.0, 5.0, "m", true);
  if (const auto n = Reader::get(m, "confirm_hits"))
    o.confirm_hits = static_cast<int>(r.integer(n, p + ".confirm_hits", 1, 100));
  o.max_coast = r.number(m, "max_coast", p + ".max_coast", o.max_coast, 0.0, 10.0, "s");
  o.max_2d_only = r.number(m, "max_2d_only", p + ".max_2d_only", o.max_2d_only, 0.0, 60.0, "s");
  o.min_speed_2d = r.number(m, "min_speed_2d", p + ".min_speed_2d", o.min_speed_2d, 0.0, 100.0, "m/s");
  if (const auto b = Reader::get(m, "explained_2d")) o.explained_2d = r.boolean(b, p + ".explained_2d");
  o.explain_radius = r.number(m, "explain_radius", p + ".explain_radius", o.explain_radius, 0.0, 5.0, "m");
  if (const auto b = Reader::get(m, "report_coasting")) o.report_coasting = r.boolean(b, p + ".report_coasting");
  o.ekf.sigma_meas = r.number(m, "sigma_meas", p + ".sigma_meas", o.ekf.sigma_meas, 0.0, 100.0, "m", true);
  o.ekf.sigma_accel =
      r.number(m, "sigma_accel", p + ".sigma_accel", o.ekf.sigma_accel, 0.0, 100.0, "m/s^2", true);
  o.ekf.sigma_turn =
      r.number(m, "sigma_turn", p + ".sigma_turn", o.ekf.sigma_turn, 0.0, 100.0, "rad/s", true);
  o.ekf.sigma_climb =
      r.number(m, "sigma_climb", p + ".sigma_climb", o.ekf.sigma_climb, 0.0, 100.0, "rad/s", true);
  validated(r, m, o, p);
}

}  // namespace

detector::DetectorConfig parse_detector_config(const std::string& yaml, const std::string& file,
                                               const std::string& name) {
  detector::DetectorConfig c = detector::default_config(name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    scenarios::fail({file, e.mark.line + 1}, "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) return c;
  const Reader r(file);
  std::vector<std::string> names = detector::available_detectors();
  for (const auto& n : detector::diagnostic_detectors()) names.push_back(n);
  r.only_keys(root, names, "the detector configuration");
  const YAML::Node sec = Reader::get(root, name);
  if (!sec) return c;
  const std::string w = name;
  if (name == "lvdot-nc" || name == "lvdot" || name == "lvdot-lidar") {
    parse_lvdot(r, sec, w, c);
    return c;
  }
  if (name == "dynablox") {
    parse_dynablox(r, sec, w, c);
    return c;
  }
  if (name == "storm") {
    r.only_keys(sec, {"mos", "cluster", "tracker", "grow", "gridnet"}, w);
    if (const auto m = Reader::get(sec, "gridnet")) parse_gridnet(r, m, w, file, c);
  } else {
    r.only_keys(sec, {"mos", "cluster", "tracker", "grow"}, w);
  }
  if (const auto m = Reader::get(sec, "mos")) parse_mos(r, m, w, c);
  if (const auto m = Reader::get(sec, "cluster")) parse_cluster(r, m, w, c);
  if (const auto m = Reader::get(sec, "tracker")) parse_tracker(r, m, w, c);
  if (const auto b = Reader::get(sec, "grow")) c.grow = r.boolean(b, w + ".grow");
  return c;
}

detector::DetectorConfig load_detector_config(const std::string& file, const std::string& name) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw scenarios::ScenarioError(file + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_detector_config(ss.str(), file, name);
}

}  // namespace storm::harness
