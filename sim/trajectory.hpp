#pragma once
// Trajectories: where a rigid frame is at time t. Sensors, rigid bodies and every part of an
// articulated body move along one. Each has a validity interval; asking outside it is an error
// (std::out_of_range naming the trajectory, the time and the interval), never an extrapolation.
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sim/types.hpp"

namespace storm::sim {

class Trajectory {
 public:
  Trajectory(std::string name, double t_begin, double t_end);
  virtual ~Trajectory() = default;

  /// T_world_frame at time t; throws std::out_of_range outside [t_begin, t_end].
  [[nodiscard]] Pose pose(double t) const {
    check_time(t);
    return pose_unchecked(t);
  }
  /// World-frame linear velocity of the frame's origin and angular velocity, by central
  /// differences (one-sided at the ends of the interval).
  [[nodiscard]] Vec3 linear_velocity(double t) const;
  [[nodiscard]] Vec3 angular_velocity(double t) const;

  [[nodiscard]] double t_begin() const { return t_begin_; }
  [[nodiscard]] double t_end() const { return t_end_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  void check_time(double t) const;

 protected:
  [[nodiscard]] virtual Pose pose_unchecked(double t) const = 0;

 private:
  std::string name_;
  double t_begin_, t_end_;
};

using TrajectoryPtr = std::shared_ptr<const Trajectory>;
constexpr double kForever = std::numeric_limits<double>::infinity();

/// Never moves.
class StaticTrajectory final : public Trajectory {
 public:
  explicit StaticTrajectory(const Pose& pose, std::string name = "static", double t_begin = -kForever,
                            double t_end = kForever);

 private:
  Pose pose_unchecked(double) const override { return pose_; }
  Pose pose_;
};

/// pose(t) = translate(v * (t - t_begin)) * start; orientation fixed.
class ConstantVelocityTrajectory final : public Trajectory {
 public:
  ConstantVelocityTrajectory(const Pose& start, const Vec3& velocity, double t_begin, double t_end,
                             std::string name = "constant-velocity");

 private:
  Pose pose_unchecked(double t) const override;
  Pose start_;
  Vec3 velocity_;
};

/// Small sinusoidal hover about a fixed pose, like a multirotor holding position: each axis moves
/// amplitude * sin(2 pi f_i t + phase_i) with f = (0.31, 0.23, 0.17) Hz and a yaw wobble.
class HoverTrajectory final : public Trajectory {
 public:
  HoverTrajectory(const Pose& centre, double amplitude, double t_begin, double t_end,
                  std::string name = "hover");

 private:
  Pose pose_unchecked(double t) const override;
  Pose centre_;
  double amplitude_;
};

/// Constant speed along straight segments through the points (optionally closing the loop); waits
/// at the last point when not looping. Orientation stays fixed unless face_travel, which turns yaw
/// to the current segment's direction (a step change at each waypoint).
class WaypointTrajectory final : public Trajectory {
 public:
  WaypointTrajectory(std::vector<Vec3> points, double speed, bool loop, double t_begin, double t_end,
                     std::string name = "waypoints", bool face_travel = false);

 private:
  Pose pose_unchecked(double t) const override;
  std::vector<Vec3> points_;
  std::vector<double> arc_;  // cumulative length at each point
  double speed_;
  bool loop_;
  bool face_travel_;
};

/// A multirotor's flight plan (sim/README.md, "Platforms"): straight legs through the points, each
/// flown from rest to rest with a raised-cosine speed profile (peak acceleration max_accel,
/// cruise at speed where the leg is long enough), optionally looping; a heading mode; the body
/// tilted to the thrust it needs for its acceleration (differential flatness: body z along
/// a + g z); and the position-hold error of a hovering multirotor added throughout. One point:
/// it holds that position (with heading spin: turns in place).
struct FlightPlan {
  std::vector<Vec3> points;  // the first is the start
  double speed = 1.0;        // m/s cruise
  double max_accel = 2.0;    // m/s^2
  bool loop = false;
  enum class Heading { fixed, path, spin } heading = Heading::fixed;
  double yaw_rate = 0.5236;  // rad/s: spin's rate; path's turn rate in place at each waypoint
  double yaw0 = 0.0;         // rad, the heading at t = 0 (fixed: always)
  double hover = 0.0;        // m, RMS horizontal position-hold error (vertical: half)
  uint64_t seed = 0;         // phases of the position-hold error
  bool tilt = true;          // body tilts with its acceleration
};

class FlightPlanTrajectory final : public Trajectory {
 public:
  /// Throws std::invalid_argument naming the trajectory and the bad value.
  FlightPlanTrajectory(FlightPlan plan, double t_begin, double t_end, std::string name = "flight");
  /// The time one loop (or the whole plan) takes, s.
  [[nodiscard]] double plan_time() const { return times_.empty() ? 0.0 : times_.back(); }

 private:
  Pose pose_unchecked(double t) const override;
  struct Seg {
    Vec3 a, b;        // a leg from a to b (a == b: a turn in place)
    double yaw_a, yaw_b;
    double t0, dur;   // start since the cycle's start, duration
    double v, ramp;   // peak speed, ramp time (move)
  };
  // Position, acceleration and heading of the plan (no hover) at cycle time u.
  void state(double u, Vec3& p, Vec3& acc, double& yaw) const;
  FlightPlan plan_;
  std::vector<Seg> segs_;
  std::vector<double> times_;  // segment end times
  struct Wave {
    double amp, freq, phase;
  };
  std::array<std::vector<Wave>, 4> waves_;  // x, y, z, yaw
};

/// Any callable; used for articulated parts whose pose comes from an animation.
class FunctionTrajectory final : public Trajectory {
 public:
  FunctionTrajectory(std::function<Pose(double)> f, double t_begin, double t_end,
                     std::string name = "function");

 private:
  Pose pose_unchecked(double t) const override { return f_(t); }
  std::function<Pose(double)> f_;
};

}  // namespace storm::sim
