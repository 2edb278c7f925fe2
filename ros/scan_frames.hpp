#pragma once
// From decoded clouds and pose messages to the detector's frames: the sensor's pose over time
// (odometry, or a chain of /tf transforms), interpolated per point for de-skewing, and a Cloud
// turned into a detector::Frame. Shared by the bag reader and storm_node; no ROS here.
#include <map>
#include <string>
#include <vector>

#include "detector/frame.hpp"
#include "ros/clouds.hpp"

namespace storm::rosio {

/// T_world_sensor over time, with the body velocity (sensor frame): linear in translation and
/// velocity, slerp in rotation between samples.
class PoseSeries {
 public:
  struct Sample {
    double t;
    detector::Pose T;
    detector::Vec3 v_body;
  };
  /// Appends a sample; false (nothing added) when t is not after the last one.
  bool add(double t, const detector::Pose& T, const detector::Vec3& v_body = detector::Vec3::Zero());
  /// One pose for all time (a chain of static transforms).
  static PoseSeries constant(const detector::Pose& T);
  /// Replaces each sample's body velocity by the central difference of the positions (for /tf,
  /// which carries none).
  void derive_velocity();
  [[nodiscard]] bool empty() const { return samples_.empty() && !constant_; }
  [[nodiscard]] size_t size() const { return samples_.size(); }
  [[nodiscard]] double first() const { return samples_.front().t; }
  [[nodiscard]] double last() const { return samples_.back().t; }
  /// Whether [a, b] lies within the samples (give or take `slack` s at either end).
  [[nodiscard]] bool covers(double a, double b, double slack = 1e-6) const;
  [[nodiscard]] detector::Pose at(double t) const;
  [[nodiscard]] detector::Vec3 v_body_at(double t) const;
  [[nodiscard]] const std::vector<Sample>& samples() const { return samples_; }

 private:
  [[nodiscard]] size_t segment(double t, double& w) const;
  std::vector<Sample> samples_;
  bool constant_ = false;
  detector::Pose fixed_ = detector::Pose::Identity();
};

/// Transforms from /tf and /tf_static, composed into WORLD -> SENSOR.
class TfTree {
 public:
  /// T_parent_child at t; false when t is not after that edge's last sample (stamps going back).
  bool add(const std::string& parent, const std::string& child, double t, const detector::Pose& T, bool is_static);
  /// WORLD -> SENSOR along the chain of parents from SENSOR up, sampled at the dynamic edges'
  /// times. Throws std::runtime_error naming the frames met when SENSOR does not lead to WORLD.
  [[nodiscard]] PoseSeries chain(const std::string& world, const std::string& sensor) const;
  [[nodiscard]] std::string frames() const;  // "a -> b, ..." (parent -> child)

 private:
  struct Edge {
    std::string parent;
    PoseSeries series;
    bool is_static = false;
  };
  std::map<std::string, Edge> by_child_;
};

/// Times of a cloud as a frame sees them: the scan's start (the header stamp, unless a point is
/// older) and its stamp (the last point's time).
void frame_times(const Cloud& cloud, double& t_start, double& stamp);

/// Which scans lie within the poses' span (each scan's [start, end], in order): `keep` per scan, and
/// the one warning line for those outside, a recording's ragged ends (empty: none). Throws
/// harness::InputError naming `where` and the spans when no scan does.
struct Coverage {
  std::vector<bool> keep;
  size_t kept = 0;
  std::string warning;
};
Coverage pose_coverage(const std::vector<std::pair<double, double>>& spans, const PoseSeries& poses,
                       const std::string& where, const std::string& topic, const std::string& pose_source);
/// Throws harness::InputError when two poses are more than `max_gap` s apart (scans between them
/// would be de-skewed across poses never measured).
void check_pose_gaps(const PoseSeries& poses, double max_gap, const std::string& where, const std::string& pose_source);

/// A scan's start and end: frame_times', or where another topic states them exactly (a simulated
/// bag's truth).
struct ScanTimes {
  double t_start = 0, stamp = 0;
};

/// A cloud as a detector frame: poses from `poses` (interpolated over [t_start, stamp], 5 ms apart),
/// or a sensor at rest at the world origin when `poses` is null; `times`, where the caller has them,
/// saves frame_times' pass over the points.
detector::Frame make_frame(const Cloud& cloud, const PoseSeries* poses, const ScanTimes* times = nullptr);

}  // namespace storm::rosio
