#include "scenarios/loader.hpp"

#include "scenarios/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace storm::scenarios {

std::string Origin::str() const { return line > 0 ? fmt::format("{}:{}", file, line) : file; }

void fail(const Origin& at, const std::string& message) {
  throw ScenarioError(fmt::format("{}: {}", at.str(), message));
}

const std::vector<std::string>& known_detectors() {
  // and lvdot-lidar, a diagnostic a suite may hold beside lvdot-nc (scenarios/suites/camera.yaml)
  static const std::vector<std::string> names = {"storm", "storm-ng", "dynablox", "lvdot-nc", "lvdot", "lvdot-lidar"};
  return names;
}

namespace detail {

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap())
      fail({file, root.IsDefined() ? root.Mark().line + 1 : 1}, "the file must be a YAML mapping");
    return root;
  } catch (const YAML::ParserException& e) {
    fail({file, e.mark.line + 1}, fmt::format("YAML syntax error: {}", e.msg));
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot read the file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace detail

namespace {

using detail::join;
using detail::parse_yaml;
using detail::parse_camera;
using detail::read_text;
using detail::Reader;

constexpr double kMaxRoom = 100.0;

PathSpec parse_path(const Reader& r, const YAML::Node& n, const std::string& where, const std::string& kind) {
  PathSpec p;
  p.origin = r.at(n);
  r.require_map(n, where);
  const YAML::Node type = Reader::get(n, "type");
  if (!type) r.fail_at(n, fmt::format("{}.type is required: random, roam or waypoints", where));
  p.type = r.choice(type, where + ".type", {"random", "roam", "waypoints"});
  if (p.type == "random") {
    r.only_keys(n, {"type", "goals"}, where);
    if (const auto g = Reader::get(n, "goals"))
      p.goals = static_cast<int>(r.integer(g, where + ".goals", 1, 1000));
  } else if (p.type == "roam") {
    r.only_keys(n, {"type"}, where);
  } else {
    r.only_keys(n, {"type", "points", "loop"}, where);
    const YAML::Node pts = Reader::get(n, "points");
    if (!pts) r.fail_at(n, fmt::format("{}.points is required for waypoints", where));
    r.require_sequence(pts, where + ".points");
    if (pts.size() < 2)
      r.fail_at(pts, fmt::format("{}.points: need at least 2 points, got {}", where, pts.size()));
    for (size_t i = 0; i < pts.size(); ++i) {
      const std::string name = fmt::format("{}.points[{}]", where, i);
      const YAML::Node q = pts[i];
      const bool three = kind == "quadcopter";
      if (!q.IsSequence() || q.size() != (three ? 3u : 2u))
        r.fail_at(q, fmt::format("{} must be [x, y]{} in metres", name, three ? " plus z: [x, y, z]" : ""));
      std::array<double, 3> v{0, 0, 0};
      for (size_t k = 0; k < q.size(); ++k)
        v[k] = r.number(q[k], fmt::format("{}[{}]", name, k), -kMaxRoom, kMaxRoom, "m");
      p.points.push_back(v);
      p.point_origins.push_back(r.at(q));
    }
    if (const auto l = Reader::get(n, "loop")) p.loop = r.boolean(l, where + ".loop");
  }
  return p;
}

ActorSpec parse_actor(const Reader& r, const YAML::Node& n, const std::string& where, double duration) {
  ActorSpec a;
  a.origin = r.at(n);
  r.require_map(n, where);
  const YAML::Node kind = Reader::get(n, "kind");
  if (!kind) r.fail_at(n, fmt::format("{}.kind is required: human, quadcopter or box", where));
  a.kind = r.choice(kind, where + ".kind", {"human", "quadcopter", "box"});
  if (a.kind == "human") {
    r.only_keys(n, {"kind", "height", "speed", "squeeze", "path", "start"}, where);
    a.height = r.number(n, "height", where + ".height", a.height, 1.2, 2.1, "m");
    a.speed = r.number(n, "speed", where + ".speed", a.speed, 0.5, 2.0, "m/s");
    if (const auto q = Reader::get(n, "squeeze")) {
      r.require_map(q, where + ".squeeze");
      r.only_keys(q, {"within", "speed"}, where + ".squeeze");
      if (!Reader::get(q, "within") || !Reader::get(q, "speed"))
        r.fail_at(q, fmt::format("{}.squeeze needs within (m) and speed (share of the walking speed)", where));
      a.squeeze_within = r.number(q, "within", where + ".squeeze.within", 0.0, 0.05, 5.0, "m");
      a.squeeze_speed = r.number(q, "speed", where + ".squeeze.speed", 1.0, 0.05, 1.0, "(share of speed)");
    }
  } else if (a.kind == "quadcopter") {
    r.only_keys(n, {"kind", "max_speed", "max_accel", "altitude", "wall_margin", "path", "start"}, where);
    a.wall_margin = r.number(n, "wall_margin", where + ".wall_margin", a.wall_margin, 0.0, 5.0, "m");
    a.max_speed = r.number(n, "max_speed", where + ".max_speed", a.max_speed, 0.5, 6.0, "m/s");
    a.max_accel = r.number(n, "max_accel", where + ".max_accel", a.max_accel, 1.0, 15.0, "m/s^2");
    if (const auto alt = Reader::get(n, "altitude")) {
      a.altitude = r.vec<2>(alt, where + ".altitude", 0.2, 20.0, "m");
      if (!(a.altitude[1] >= a.altitude[0] + 0.2))
        r.fail_at(alt, fmt::format(
                           "{}.altitude = [{}, {}]: the upper bound must exceed the lower by at least 0.2 m",
                           where, a.altitude[0], a.altitude[1]));
    }
  } else {
    r.only_keys(n, {"kind", "size", "speed", "path", "start"}, where);
    if (const auto s = Reader::get(n, "size")) a.size = r.vec<3>(s, where + ".size", 0.05, 5.0, "m");
    a.speed = r.number(n, "speed", where + ".speed", 1.0, 0.1, 10.0, "m/s");
  }
  if (const auto p = Reader::get(n, "path"))
    a.path = parse_path(r, p, where + ".path", a.kind);
  else
    a.path.origin = a.origin;
  if (a.kind == "box" && a.path.type == "roam")
    fail(a.path.origin, fmt::format("{}.path.type = 'roam': for people and quadcopters; a box takes random or "
                                    "waypoints",
                                    where));
  if (a.kind == "quadcopter" && a.path.type == "waypoints")
    for (size_t i = 0; i < a.path.points.size(); ++i) {
      const double z = a.path.points[i][2];
      if (z < a.altitude[0] || z > a.altitude[1])
        fail(a.path.point_origins[i],
             fmt::format("{}.path.points[{}] z = {}: outside the altitude range [{}, {}] m", where, i, z,
                         a.altitude[0], a.altitude[1]));
    }
  a.start = r.number(n, "start", where + ".start", 0.0, 0.0, duration, "s");
  if (a.start >= duration)
    r.fail_at(Reader::get(n, "start"), fmt::format("{}.start = {}: must be before the end of the "
                                                   "scenario ({} s)",
                                                   where, a.start, duration));
  return a;
}

FixedObstacle parse_fixed(const Reader& r, const YAML::Node& n, const std::string& where) {
  FixedObstacle o;
  o.origin = r.at(n);
  r.require_map(n, where);
  const YAML::Node kind = Reader::get(n, "kind");
  if (!kind) r.fail_at(n, fmt::format("{}.kind is required: table, pillar, panel or box", where));
  o.kind = r.choice(kind, where + ".kind", {"table", "pillar", "panel", "box"});
  std::vector<std::string> keys = {"kind", "at", "yaw"};
  if (o.kind == "table") keys.insert(keys.end(), {"height", "size"});
  if (o.kind == "pillar") keys.insert(keys.end(), {"height"});
  if (o.kind == "panel") keys.insert(keys.end(), {"height", "width"});
  if (o.kind == "box") keys.insert(keys.end(), {"size"});
  r.only_keys(n, keys, where + fmt::format(" (a {})", o.kind));
  const YAML::Node at = Reader::get(n, "at");
  if (!at) r.fail_at(n, fmt::format("{}.at is required: [x, y] in metres", where));
  o.at = r.vec<2>(at, where + ".at", -kMaxRoom, kMaxRoom, "m");
  o.yaw_deg = r.number(n, "yaw", where + ".yaw", 0.0, -360, 360, "degrees");
  if (const auto h = Reader::get(n, "height")) {
    const double lo = o.kind == "table" ? 0.4 : 0.3;
    o.height = r.number(h, where + ".height", lo, 3.0, "m");
  }
  if (const auto w = Reader::get(n, "width")) o.width = r.number(w, where + ".width", 0.2, 5.0, "m");
  if (const auto s = Reader::get(n, "size")) {
    if (o.kind == "table") {
      const auto v = r.vec<2>(s, where + ".size", 0.3, 4.0, "m");
      o.size = std::array<double, 3>{v[0], v[1], 0.03};
    } else {
      o.size = r.vec<3>(s, where + ".size", 0.05, 5.0, "m");
    }
  }
  return o;
}

// sensor.motion: static, hover, waypoints or flight, with each type's keys.
void parse_sensor_motion(const Reader& r, const YAML::Node& m, SensorSpec& s) {
  r.require_map(m, "sensor.motion");
  const YAML::Node type = Reader::get(m, "type");
  if (!type) r.fail_at(m, "sensor.motion.type is required: static, hover, waypoints or flight");
  s.motion = r.choice(type, "sensor.motion.type", {"static", "hover", "waypoints", "flight"});
  if (s.motion == "static") r.only_keys(m, {"type"}, "sensor.motion (static)");
  if (s.motion == "hover") {
    r.only_keys(m, {"type", "amplitude"}, "sensor.motion (hover)");
    s.hover_amplitude =
        r.number(m, "amplitude", "sensor.motion.amplitude", s.hover_amplitude, 0.0, 1.0, "m");
  }
  if (s.motion == "waypoints") {
    r.only_keys(m, {"type", "points", "speed"}, "sensor.motion (waypoints)");
    const YAML::Node pts = Reader::get(m, "points");
    if (!pts) r.fail_at(m, "sensor.motion.points is required for waypoints");
    r.require_sequence(pts, "sensor.motion.points");
    if (pts.size() < 1) r.fail_at(pts, "sensor.motion.points: need at least one point");
    for (size_t i = 0; i < pts.size(); ++i)
      s.waypoints.push_back(
          r.vec<3>(pts[i], fmt::format("sensor.motion.points[{}]", i), -kMaxRoom, kMaxRoom, "m"));
    s.waypoint_speed = r.number(m, "speed", "sensor.motion.speed", s.waypoint_speed, 0.0, 5.0, "m/s", true);
  }
  if (s.motion == "flight") {
    r.only_keys(m, {"type", "points", "speed", "max_accel", "loop", "heading", "yaw_rate", "hover", "tilt"},
                "sensor.motion (flight)");
    if (const YAML::Node pts = Reader::get(m, "points")) {
      r.require_sequence(pts, "sensor.motion.points");
      for (size_t i = 0; i < pts.size(); ++i)
        s.waypoints.push_back(
            r.vec<3>(pts[i], fmt::format("sensor.motion.points[{}]", i), -kMaxRoom, kMaxRoom, "m"));
    }
    s.waypoint_speed = r.number(m, "speed", "sensor.motion.speed", s.waypoint_speed, 0.0, 5.0, "m/s", true);
    s.max_accel = r.number(m, "max_accel", "sensor.motion.max_accel", s.max_accel, 0.0, 10.0, "m/s^2", true);
    if (const auto b = Reader::get(m, "loop")) s.loop = r.boolean(b, "sensor.motion.loop");
    if (const auto h = Reader::get(m, "heading"))
      s.heading = r.choice(h, "sensor.motion.heading", {"fixed", "path", "spin"});
    s.yaw_rate_deg = r.number(m, "yaw_rate", "sensor.motion.yaw_rate", s.yaw_rate_deg, 0.0, 360.0, "deg/s");
    s.hover_amplitude = r.number(m, "hover", "sensor.motion.hover", 0.0, 0.0, 0.5, "m");
    if (const auto b = Reader::get(m, "tilt")) s.tilt = r.boolean(b, "sensor.motion.tilt");
    if (s.heading == "path" && !(s.yaw_rate_deg > 0))
      r.fail_at(m, "sensor.motion.yaw_rate must be above 0 for heading: path (the turn rate at each waypoint)");
  }
}

// sensor.odometry_noise: the velocity noise, and the estimated pose's errors (model: estimated).
void parse_odometry_noise(const Reader& r, const YAML::Node& m, SensorSpec& s) {
  r.only_keys(m, {"velocity_sigma", "model", "position_sigma", "yaw_sigma", "drift", "yaw_drift", "latency"},
              "sensor.odometry_noise");
  s.velocity_sigma = r.number(m, "velocity_sigma", "sensor.odometry_noise.velocity_sigma", s.velocity_sigma,
                              0.0, 10.0, "m/s");
  if (const auto k = Reader::get(m, "model"))
    s.odometry = r.choice(k, "sensor.odometry_noise.model", {"exact", "estimated"});
  const bool est = s.odometry == "estimated";
  for (const char* key : {"position_sigma", "yaw_sigma", "drift", "yaw_drift", "latency"})
    if (Reader::get(m, key) && !est)
      r.fail_at(Reader::get(m, key), fmt::format("sensor.odometry_noise.{} needs model: estimated (the pose "
                                                 "is exact otherwise)", key));
  s.position_sigma =
      r.number(m, "position_sigma", "sensor.odometry_noise.position_sigma", s.position_sigma, 0.0, 1.0, "m");
  s.yaw_sigma_deg = r.number(m, "yaw_sigma", "sensor.odometry_noise.yaw_sigma", s.yaw_sigma_deg, 0.0, 10.0, "deg");
  s.drift = r.number(m, "drift", "sensor.odometry_noise.drift", s.drift, 0.0, 0.5, "(fraction of distance)");
  s.yaw_drift_deg =
      r.number(m, "yaw_drift", "sensor.odometry_noise.yaw_drift", s.yaw_drift_deg, 0.0, 10.0, "deg/m");
  s.latency = r.number(m, "latency", "sensor.odometry_noise.latency", s.latency, 0.0, 0.5, "s");
}

SensorSpec parse_sensor(const Reader& r, const YAML::Node& n) {
  SensorSpec s;
  s.origin = r.at(n);
  r.only_keys(n, {"model", "mount", "keep_out", "motion", "noise", "odometry_noise"}, "sensor");
  s.keep_out = r.number(n, "keep_out", "sensor.keep_out", s.keep_out, 0.2, 3.0, "m");
  if (const auto m = Reader::get(n, "model")) s.model = r.choice(m, "sensor.model", {"mid360"});
  if (const auto m = Reader::get(n, "mount")) {
    r.only_keys(m, {"at", "rpy"}, "sensor.mount");
    if (const auto a = Reader::get(m, "at"))
      s.mount_at = r.vec<3>(a, "sensor.mount.at", -kMaxRoom, kMaxRoom, "m");
    if (const auto a = Reader::get(m, "rpy"))
      s.mount_rpy_deg = r.vec<3>(a, "sensor.mount.rpy", -360, 360, "degrees");
  }
  if (const auto m = Reader::get(n, "motion")) parse_sensor_motion(r, m, s);
  if (const auto m = Reader::get(n, "noise")) {
    r.only_keys(m, {"range_sigma", "angle_sigma", "dropout", "beam_divergence", "mix_gap"}, "sensor.noise");
    s.range_sigma = r.number(m, "range_sigma", "sensor.noise.range_sigma", s.range_sigma, 0.0, 1.0, "m");
    s.angle_sigma_deg =
        r.number(m, "angle_sigma", "sensor.noise.angle_sigma", s.angle_sigma_deg, 0.0, 5.0, "degrees");
    s.dropout = r.number(m, "dropout", "sensor.noise.dropout", s.dropout, 0.0, 0.99, "(probability)");
    s.beam_divergence_deg = r.number(m, "beam_divergence", "sensor.noise.beam_divergence", s.beam_divergence_deg,
                                     0.0, 2.0, "degrees (full angle)");
    s.mix_gap = r.number(m, "mix_gap", "sensor.noise.mix_gap", s.mix_gap, 0.01, 10.0, "m");
  }
  if (const auto m = Reader::get(n, "odometry_noise")) parse_odometry_noise(r, m, s);
  return s;
}

}  // namespace

ScenarioSpec parse_scenario(const std::string& text, const std::string& file) {
  const YAML::Node root = parse_yaml(text, file);
  const Reader r(file);
  ScenarioSpec s;
  s.file = file;
  r.only_keys(root,
              {"name", "description", "seed", "duration", "burn_in", "room", "obstacles", "sensor", "sensors", "actors",
               "faults"},
              "the scenario");
  const YAML::Node name = Reader::get(root, "name");
  if (!name) fail({file, 1}, "name is required ([a-z0-9_-]+)");
  s.name = r.string(name, "name");
  if (!std::regex_match(s.name, std::regex("[a-z0-9_-]+")))
    r.fail_at(name, fmt::format("name = '{}': allowed lower-case letters, digits, '_' and '-'", s.name));
  if (const auto d = Reader::get(root, "description")) s.description = r.string(d, "description");
  if (const auto v = Reader::get(root, "seed"))
    s.seed = static_cast<uint64_t>(r.integer(v, "seed", 0, INT64_MAX));
  s.duration = r.number(root, "duration", "duration", s.duration, 0.1, 3600.0, "s");
  s.burn_in = r.number(root, "burn_in", "burn_in", s.burn_in, 0.0, 3600.0, "s");
  if (s.burn_in >= s.duration)
    r.fail_at(Reader::get(root, "burn_in") ? Reader::get(root, "burn_in") : root,
              fmt::format("burn_in = {}: must be shorter than duration ({} s)", s.burn_in, s.duration));
  if (const auto room = Reader::get(root, "room")) {
    r.only_keys(room, {"size"}, "room");
    if (const auto sz = Reader::get(room, "size")) {
      s.room.size = r.vec<3>(sz, "room.size", 1.0, kMaxRoom, "m");
      if (s.room.size[2] > 20.0)
        r.fail_at(sz, fmt::format("room.size[2] = {}: allowed 1 .. 20 m", s.room.size[2]));
    }
  }
  if (const auto obs = Reader::get(root, "obstacles")) {
    r.only_keys(obs, {"random", "fixed"}, "obstacles");
    if (const auto rnd = Reader::get(obs, "random")) {
      r.only_keys(rnd, {"count", "kinds", "min_gap", "keep_clear", "layout", "group", "surround"}, "obstacles.random");
      RandomObstacles& ro = s.obstacles.random;
      ro.origin = r.at(rnd);
      if (const auto c = Reader::get(rnd, "count")) {
        ro.count = static_cast<int>(r.integer(c, "obstacles.random.count", 0, 200));
        ro.origin = r.at(c);
      }
      if (const auto k = Reader::get(rnd, "kinds")) {
        r.require_sequence(k, "obstacles.random.kinds");
        if (k.size() == 0)
          r.fail_at(k, "obstacles.random.kinds: name at least one of table, pillar, panel, box");
        ro.kinds.clear();
        for (size_t i = 0; i < k.size(); ++i)
          ro.kinds.push_back(r.choice(k[i], fmt::format("obstacles.random.kinds[{}]", i),
                                      {"table", "pillar", "panel", "box"}));
      }
      ro.min_gap = r.number(rnd, "min_gap", "obstacles.random.min_gap", ro.min_gap, 0.0, 5.0, "m");
      ro.keep_clear =
          r.number(rnd, "keep_clear", "obstacles.random.keep_clear", ro.keep_clear, 0.0, 10.0, "m");
      if (const auto l = Reader::get(rnd, "layout"))
        ro.layout = r.choice(l, "obstacles.random.layout", {"corridors", "lab"});
      ro.group = r.number(rnd, "group", "obstacles.random.group", ro.group, 0.0, 1.0, "");
      ro.surround = r.number(rnd, "surround", "obstacles.random.surround", ro.surround, 0.0, 1.0, "");
    }
    if (const auto fx = Reader::get(obs, "fixed")) {
      r.require_sequence(fx, "obstacles.fixed");
      for (size_t i = 0; i < fx.size(); ++i)
        s.obstacles.fixed.push_back(parse_fixed(r, fx[i], fmt::format("obstacles.fixed[{}]", i)));
    }
  }
  if (const auto sen = Reader::get(root, "sensor"))
    s.sensor = parse_sensor(r, sen);
  else
    s.sensor.origin = {file, 1};
  s.camera.origin = {file, 1};
  if (const auto sens = Reader::get(root, "sensors")) {
    r.only_keys(sens, {"camera"}, "sensors");
    if (const auto cam = Reader::get(sens, "camera")) s.camera = parse_camera(r, cam);
  }
  if (const auto act = Reader::get(root, "actors")) {
    r.require_sequence(act, "actors");
    for (size_t i = 0; i < act.size(); ++i)
      s.actors.push_back(parse_actor(r, act[i], fmt::format("actors[{}]", i), s.duration));
  }
  if (const auto f = Reader::get(root, "faults")) s.faults = detail::parse_faults(r, f, s.duration);
  return s;
}

ScenarioSpec load_scenario(const std::string& path) { return parse_scenario(read_text(path), path); }

}  // namespace storm::scenarios
