#pragma once
// What LV-DOT's stages hand each other (the original's box3D, clusters and sensor poses).
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace storm::detector::lvdot {

/// The original's box3D: a centre, full widths, the filter's velocity and acceleration and the
/// classification's flags.
struct Box {
  double x = 0, y = 0, z = 0;
  double x_width = 0, y_width = 0, z_width = 0;
  double Vx = 0, Vy = 0, Ax = 0, Ay = 0;
  bool is_human = false;             // a YOLO person box fell on it
  bool is_dynamic = false;
  bool is_dynamic_candidate = false; // passed the vote and the filter's speed in its tick
};

using Points = std::vector<Eigen::Vector3d>;
/// A cluster's points, shared by the track histories that hold it (they never change).
using SharedPoints = std::shared_ptr<const Points>;

/// A pose as the original keeps it: a position and a rotation matrix.
struct SensorPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
};

/// A detector's clusters with their boxes, parallel vectors as the original keeps them.
struct Detections {
  std::vector<Box> boxes;
  std::vector<SharedPoints> clusters;
  std::vector<Eigen::Vector3d> centers;  // the points' centroid
};

/// A double converted to int the way the compiled original's x86 instruction (cvttsd2si) does it:
/// truncated, and INT_MIN where C++ leaves it undefined (out of int's range, or NaN).
inline int x86_int(double v) {
  if (!(v > -2147483649.0 && v < 2147483648.0)) return std::numeric_limits<int>::min();
  return static_cast<int>(v);
}

}  // namespace storm::detector::lvdot
