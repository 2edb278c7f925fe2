#pragma once
// Trajectories: where a rigid frame is at time t. Sensors, rigid bodies and every part of an
// articulated body move along one. Each has a validity interval; asking outside it is an error
// (std::out_of_range naming the trajectory, the time and the interval), never an extrapolation.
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
