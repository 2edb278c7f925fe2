#pragma once
// Basic geometric types shared by the simulator. SI units, z up.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace storm::sim {

using Vec3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;  // T_a_b maps points in frame b into frame a

/// Axis-aligned box in some frame; empty() until a point is added.
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  [[nodiscard]] bool empty() const { return !(min.array() <= max.array()).all(); }
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
  [[nodiscard]] Vec3 size() const { return max - min; }
};

/// Pose from translation and roll-pitch-yaw (radians, applied as Rz(yaw) * Ry(pitch) * Rx(roll)).
inline Pose make_pose(const Vec3& t, double roll = 0, double pitch = 0, double yaw = 0) {
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

constexpr double kDegToRad = 0.017453292519943295;
constexpr double kRadToDeg = 57.29577951308232;

}  // namespace storm::sim
