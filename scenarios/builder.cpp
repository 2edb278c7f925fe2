#include "scenarios/builder.hpp"

#include <cmath>

#include <fmt/format.h>

#include "scenarios/actor_paths.hpp"
#include "scenarios/human.hpp"
#include "scenarios/loader.hpp"

namespace storm::scenarios {

using sim::Vec3;

namespace {

constexpr double kTrajectoryMargin = 0.5;      // s of trajectory beyond the last frame

float reflectivity_of(const std::string& kind) {
  if (kind == "pillar") return 0.35f;  // foam
  if (kind == "panel") return 0.4f;
  return 0.5f;
}

// The sensor's platform as an obstacle for walkers and flyers: nobody walks through it.
Obstacle sensor_keep_out(const SensorSpec& s) {
  Obstacle o;
  o.name = "sensor";
  o.kind = "sensor";
  o.footprint = {Vec2(s.mount_at[0], s.mount_at[1]), Vec2(s.keep_out, s.keep_out), 0.0};
  o.height = s.mount_at[2] + 0.2;
  for (const auto& p : s.waypoints) o.height = std::max(o.height, p[2] + 0.2);
  return o;
}

sim::SensorRig make_rig(const ScenarioSpec& spec, const std::vector<Obstacle>& obstacles, double t_end) {
  const SensorSpec& s = spec.sensor;
  const Vec3 at(s.mount_at[0], s.mount_at[1], s.mount_at[2]);
  const double rx = spec.room.size[0], ry = spec.room.size[1], rz = spec.room.size[2];
  auto inside = [&](const Vec3& p, const std::string& what) {
    if (std::abs(p.x()) >= rx / 2 - 0.1 || std::abs(p.y()) >= ry / 2 - 0.1 || p.z() <= 0.05 ||
        p.z() >= rz - 0.05)
      fail(s.origin,
           fmt::format("{} [{}, {}, {}] is outside the {} x {} x {} m room (allowed: 0.1 m inside the walls)",
                       what, p.x(), p.y(), p.z(), rx, ry, rz));
    for (const auto& o : obstacles)
      if (p.z() < o.height + 0.05 && distance(o.footprint, p.head<2>()) < 0.1)
        fail(s.origin, fmt::format("{} [{}, {}, {}] is inside obstacle {} (a {})", what, p.x(), p.y(), p.z(),
                                   o.name, o.kind));
  };
  inside(at, "sensor.mount.at");
  const sim::Pose mount =
      sim::make_pose(at, s.mount_rpy_deg[0] * sim::kDegToRad, s.mount_rpy_deg[1] * sim::kDegToRad,
                     s.mount_rpy_deg[2] * sim::kDegToRad);
  sim::SensorRig rig;
  if (s.motion == "static") {
    rig.platform = std::make_shared<sim::StaticTrajectory>(mount, "sensor", 0.0, t_end);
  } else if (s.motion == "hover") {
    rig.platform = std::make_shared<sim::HoverTrajectory>(mount, s.hover_amplitude, 0.0, t_end, "sensor");
  } else if (s.motion == "flight") {
    sim::FlightPlan plan;
    plan.points = {at};
    for (size_t i = 0; i < s.waypoints.size(); ++i) {
      const Vec3 p(s.waypoints[i][0], s.waypoints[i][1], s.waypoints[i][2]);
      const std::string what = fmt::format("sensor.motion.points[{}]", i);
      inside(p, what);
      if (std::max(std::abs(p.x() - at.x()), std::abs(p.y() - at.y())) > s.keep_out + 1e-9)
        fail(s.origin, fmt::format("{} [{}, {}, {}] is {:.2f} m from sensor.mount.at: a flight stays within "
                                   "sensor.keep_out ({} m, the square walkers keep off) of it",
                                   what, p.x(), p.y(), p.z(),
                                   std::max(std::abs(p.x() - at.x()), std::abs(p.y() - at.y())), s.keep_out));
      if ((p - plan.points.back()).norm() < 1e-6)
        fail(s.origin, fmt::format("sensor.motion.points[{}] repeats the point before it", i));
      // The leg to it must stay clear of the obstacles too.
      for (int k = 1; k < 20; ++k)
        inside(plan.points.back() + (p - plan.points.back()) * (k / 20.0), "the leg to " + what + ", at");
      plan.points.push_back(p);
    }
    plan.speed = s.waypoint_speed;
    plan.max_accel = s.max_accel;
    plan.loop = s.loop;
    plan.heading = s.heading == "path"   ? sim::FlightPlan::Heading::path
                   : s.heading == "spin" ? sim::FlightPlan::Heading::spin
                                         : sim::FlightPlan::Heading::fixed;
    plan.yaw_rate = s.yaw_rate_deg * sim::kDegToRad;
    plan.yaw0 = s.mount_rpy_deg[2] * sim::kDegToRad;
    plan.hover = s.hover_amplitude;
    plan.seed = spec.seed;
    plan.tilt = s.tilt;
    rig.platform = std::make_shared<sim::FlightPlanTrajectory>(plan, 0.0, t_end, "sensor");
    // The mount's roll and pitch relative to the airframe; its yaw is the plan's heading.
    rig.T_platform_sensor.linear() =
        sim::make_pose(Vec3::Zero(), s.mount_rpy_deg[0] * sim::kDegToRad, s.mount_rpy_deg[1] * sim::kDegToRad, 0)
            .linear();
  } else {
    std::vector<Vec3> pts{at};
    for (size_t i = 0; i < s.waypoints.size(); ++i) {
      const Vec3 p(s.waypoints[i][0], s.waypoints[i][1], s.waypoints[i][2]);
      inside(p, fmt::format("sensor.motion.points[{}]", i));
      if ((p - pts.back()).norm() < 1e-6)
        fail(s.origin, fmt::format("sensor.motion.points[{}] repeats the point before it", i));
      pts.push_back(p);
    }
    rig.platform =
        std::make_shared<sim::WaypointTrajectory>(pts, s.waypoint_speed, false, 0.0, t_end, "sensor");
    rig.T_platform_sensor.linear() = mount.linear();
  }
  return rig;
}

}  // namespace

double walking_clearance(double height, double build) { return human_half_width({height, build}) + 0.08; }

uint64_t BuiltScenario::frames() const {
  return static_cast<uint64_t>(std::floor(spec.duration * sim_config.sensor.frame_rate + 1e-9));
}

namespace {

sim::SimulatorConfig simulator_config(const ScenarioSpec& spec) {
  sim::SimulatorConfig cfg;
  cfg.seed = spec.seed;
  cfg.sensor.range_sigma = spec.sensor.range_sigma;
  cfg.sensor.angle_sigma_deg = spec.sensor.angle_sigma_deg;
  cfg.sensor.dropout = spec.sensor.dropout;
  cfg.sensor.beam_divergence_deg = spec.sensor.beam_divergence_deg;
  cfg.sensor.mix_gap = spec.sensor.mix_gap;
  cfg.velocity_sigma = spec.sensor.velocity_sigma;
  if (spec.sensor.odometry == "estimated") {
    cfg.odometry.estimated = true;
    cfg.odometry.position_sigma = spec.sensor.position_sigma;
    cfg.odometry.yaw_sigma = spec.sensor.yaw_sigma_deg * sim::kDegToRad;
    cfg.odometry.drift = spec.sensor.drift;
    cfg.odometry.yaw_drift = spec.sensor.yaw_drift_deg * sim::kDegToRad;
    cfg.odometry.latency = spec.sensor.latency;
  }
  return cfg;
}

}  // namespace

sim::CameraConfig camera_config(const CameraSpec& c) {
  sim::CameraConfig k;
  k.intrinsics = {c.width, c.height, c.fx, c.fy, c.cx, c.cy};
  // The camera body (x forward, z up) in the LiDAR's frame, then the optical frame (z forward,
  // x right, y down) in the body's.
  const sim::Pose body = sim::make_pose(Vec3(c.mount_at[0], c.mount_at[1], c.mount_at[2]),
                                        c.mount_rpy_deg[0] * sim::kDegToRad, c.mount_rpy_deg[1] * sim::kDegToRad,
                                        c.mount_rpy_deg[2] * sim::kDegToRad);
  sim::Pose optical = sim::Pose::Identity();
  optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  k.T_sensor_camera = body * optical;
  k.rate = c.rate;
  k.exposure = c.exposure;
  k.min_depth = c.min_depth;
  k.max_depth = c.max_depth;
  k.noise = c.noise;
  return k;
}

sim::PersonDetectorConfig person_detector_config(const CameraSpec& c) {
  sim::PersonDetectorConfig p;
  p.p_max = c.p_max;
  p.half_height = c.half_height;
  p.min_visible = c.min_visible;
  p.full_visible = c.full_visible;
  p.box_sigma = c.box_sigma;
  p.false_rate = c.false_rate;
  return p;
}

BuiltScenario build_scenario(const ScenarioSpec& in, std::optional<uint64_t> seed) {
  BuiltScenario b{in, {}, sim::World(), {}, {}, {}, {}};
  ScenarioSpec& spec = b.spec;
  if (seed) spec.seed = *seed;
  const double t_end = spec.duration + kTrajectoryMargin;
  b.obstacles = place_obstacles(spec);
  b.world.set_room(Vec3(spec.room.size[0], spec.room.size[1], spec.room.size[2]), 0.6f, "room");
  for (const auto& o : b.obstacles)
    b.world.add_obstacle(o.name, o.mesh, o.footprint, o.height, reflectivity_of(o.kind));
  b.rig = make_rig(spec, b.obstacles, t_end);
  b.sim_config = simulator_config(spec);
  b.camera = camera_config(spec.camera);
  b.person_detector = person_detector_config(spec.camera);
  try {
    b.camera.validate();
    b.person_detector.validate();
  } catch (const std::invalid_argument& e) {
    fail(spec.camera.origin, fmt::format("sensors.camera: {}", e.what()));
  }
  std::vector<Obstacle> keep_out = b.obstacles;
  keep_out.push_back(sensor_keep_out(spec.sensor));
  add_people(b, keep_out, t_end);  // first: they walk together
  // Quadcopters and boxes, in the order of the file.
  for (size_t i = 0; i < spec.actors.size(); ++i) {
    if (spec.actors[i].kind == "quadcopter") add_quadcopter(b, i, keep_out, t_end);
    else if (spec.actors[i].kind == "box") add_box(b, i, keep_out, t_end);
  }
  return b;
}

}  // namespace storm::scenarios
