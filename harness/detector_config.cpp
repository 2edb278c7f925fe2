#include "harness/detector_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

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

// lvdot-nc: its one section, lvdot.
void parse_lvdot(const Reader& r, const YAML::Node& sec, const std::string& w, detector::DetectorConfig& c) {
  r.only_keys(sec, {"lvdot"}, w);
  if (const auto m = Reader::get(sec, "lvdot")) {
    const std::string p = w + ".lvdot";
    r.only_keys(m,
                {"z_floor", "z_ceiling", "max_range", "downsample", "eps", "min_neighbours", "min_points",
                 "history", "point_speed", "moving_share", "consecutive", "gate", "max_size_change",
                 "max_extent_xy", "max_height", "min_height", "sigma_meas", "sigma_jerk", "max_coast", "camera"},
                p);
    auto& o = c.lvdot;
    // Numbers and integers of a section `at` named `prefix`: lvdot's, then its camera's.
    const YAML::Node* at = &m;  // a pointer: assigning a YAML::Node writes into the node it refers to
    std::string prefix = p;
    const auto num = [&](const char* key, double& v, double lo, double hi, const char* unit, bool open_lo) {
      v = r.number(*at, key, prefix + "." + key, v, lo, hi, unit, open_lo);
    };
    const auto integer = [&](const char* key, int& v, int64_t lo, int64_t hi) {
      if (const auto n = Reader::get(*at, key)) v = static_cast<int>(r.integer(n, prefix + "." + key, lo, hi));
    };
    num("z_floor", o.z_floor, -100.0, 100.0, "m", false);
    num("z_ceiling", o.z_ceiling, -100.0, 100.0, "m", false);
    num("max_range", o.max_range, 0.0, 100.0, "m", true);
    num("downsample", o.downsample, 0.01, 1.0, "m", false);
    num("eps", o.eps, 0.0, 2.0, "m", true);
    integer("min_neighbours", o.min_neighbours, 1, 1000);
    integer("min_points", o.min_points, 1, 100000);
    integer("history", o.history, 1, 50);
    num("point_speed", o.point_speed, 0.0, 100.0, "m/s", true);
    num("moving_share", o.moving_share, 0.0, 1.0, "", true);
    integer("consecutive", o.consecutive, 1, 50);
    num("gate", o.gate, 0.0, 5.0, "m", true);
    num("max_extent_xy", o.max_extent_xy, 0.0, 100.0, "m", true);
    num("max_size_change", o.max_size_change, 0.0, 100.0, "m", true);
    num("max_height", o.max_height, 0.0, 100.0, "m", true);
    num("min_height", o.min_height, 0.0, 100.0, "m", false);
    num("sigma_meas", o.sigma_meas, 0.0, 100.0, "m", true);
    num("sigma_jerk", o.sigma_jerk, 0.0, 1000.0, "m/s^3", true);
    num("max_coast", o.max_coast, 0.0, 10.0, "s", false);
    if (const auto cam = Reader::get(m, "camera")) {  // lvdot's camera branch (lvdot-nc ignores it)
      r.only_keys(cam,
                  {"skip", "margin", "min_depth", "max_depth", "voxel", "voxel_points", "eps", "min_neighbours",
                   "min_points", "max_object_xy", "max_object_z", "fuse_iou"},
                  p + ".camera");
      auto& k = o.camera;
      at = &cam;  // from here on, num and integer read the camera section
      prefix = p + ".camera";
      integer("skip", k.skip, 1, 64);
      integer("margin", k.margin, 0, 1000);
      num("min_depth", k.min_depth, 0.0, 65.0, "m", false);
      num("max_depth", k.max_depth, 0.0, 65.0, "m", true);
      num("voxel", k.voxel, 0.01, 1.0, "m", false);
      integer("voxel_points", k.voxel_points, 1, 100000);
      num("eps", k.eps, 0.0, 2.0, "m", true);
      integer("min_neighbours", k.min_neighbours, 1, 1000);
      integer("min_points", k.min_points, 1, 100000);
      num("max_object_xy", k.max_object_xy, 0.0, 100.0, "m", true);
      num("max_object_z", k.max_object_z, 0.0, 100.0, "m", true);
      num("fuse_iou", k.fuse_iou, 0.0, 0.999, "", false);
    }
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      r.fail_at(m, e.what());
    }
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
  r.only_keys(m, {"model", "threshold", "min_cells", "threads", "peak_radius"}, p);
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
  if (const auto n = Reader::get(m, "threads"))
    o.threads = static_cast<int>(r.integer(n, p + ".threads", 1, 64));
}

void parse_mos(const Reader& r, const YAML::Node& m, const std::string& w, detector::DetectorConfig& c) {
  const std::string p = w + ".mos";
  r.only_keys(m,
              {"tau_u", "tau_o", "free_margin", "min_range", "max_range", "resolution", "radius", "z_min",
               "z_max", "static_spreads", "observed_neighbours", "blocked_keeps_occupied", "fov_min", "fov_max",
               "edge_guard", "edge_margin"},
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
  validated(r, m, o, p);
}

void parse_cluster(const Reader& r, const YAML::Node& m, const std::string& w, detector::DetectorConfig& c) {
  const std::string p = w + ".cluster";
  r.only_keys(m, {"voxel", "min_points", "min_density", "nn_radius", "max_touching", "nn_check"}, p);
  auto& o = c.cluster;
  o.voxel = r.number(m, "voxel", p + ".voxel", o.voxel, 0.02, 2.0, "m");
  if (const auto n = Reader::get(m, "min_points"))
    o.min_points = static_cast<int>(r.integer(n, p + ".min_points", 1, 100000));
  o.min_density = r.number(m, "min_density", p + ".min_density", o.min_density, 0.0, 1e6, "points/m^3");
  o.nn_radius = r.number(m, "nn_radius", p + ".nn_radius", o.nn_radius, 0.0, 2.0, "m", true);
  o.max_touching = r.number(m, "max_touching", p + ".max_touching", o.max_touching, 0.0, 1.0, "");
  if (const auto b = Reader::get(m, "nn_check")) o.nn_check = r.boolean(b, p + ".nn_check");
  validated(r, m, o, p);
}

void parse_tracker(const Reader& r, const YAML::Node& m, const std::string& w, detector::DetectorConfig& c) {
  const std::string p = w + ".tracker";
  r.only_keys(m,
              {"gate", "confirm_hits", "max_coast", "max_2d_only", "min_speed_2d", "explained_2d", "explain_radius",
               "sigma_meas", "sigma_accel", "sigma_turn", "sigma_climb"},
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
  if (name == "lvdot-nc" || name == "lvdot") {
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
