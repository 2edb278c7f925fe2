#pragma once
// What every detector consumes: one LiDAR scan as a real Livox driver and odometry would give it.
// No simulator types and no ground truth, so that recorded real scans go through the same API.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/pose_track.hpp"

namespace storm::detector {

using Vec3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;

struct FramePoint {
  float x, y, z;    // m, sensor frame at the point's own firing time
  float intensity;  // 0..255
  float t;          // s since the frame's first firing
};

/// The sensor's pose over the frame, for de-skewing: T_world_sensor sampled uniformly.
using PoseTrack = common::PoseTrack;

/// One depth-camera frame with a 2D person detector's boxes, as an RGB-D camera and a closed-set
/// network (YOLO) give them to LV-DOT.
struct CameraObservation {
  double stamp = 0;  // s, middle of the exposure
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;   // px, pinhole
  Pose T_world_camera = Pose::Identity();  // the optical frame (x right, y down, z forward)
  std::vector<float> depth;                // m along the optical axis, row-major; 0: no depth
  struct Box {
    float u0, v0, u1, v1;  // px, image coordinates
    float score;
  };
  std::vector<Box> people;  // the 2D detector's person boxes
};

struct Frame {
  double t_start = 0;  // s, first firing
  double stamp = 0;    // s, last firing: detections are positions at this time
  std::vector<FramePoint> points;
  Pose T_world_sensor = Pose::Identity();  // at the stamp
  PoseTrack sensor_poses;                  // over [t_start, stamp]; empty: T_world_sensor throughout
  Vec3 v_body = Vec3::Zero();              // m/s, the sensor's velocity in its own frame
  /// The latest camera frame at or before the stamp, where the platform has a camera and the
  /// job's detectors use it; none otherwise.
  std::shared_ptr<const CameraObservation> camera;
  /// Ground truth, never a sensor's: the world xy (box centre) of every actor moving faster than
  /// 0.2 m/s with a return in this scan. Only for `storm-oracle` (what a perfect GridNet could add
  /// through Algorithm 1), and only where the source has truth; none otherwise.
  std::shared_ptr<const std::vector<Eigen::Vector2d>> truth_2d;
};

/// Input problems a detector met and survived: rejected frames are skipped whole (the state stays
/// as it was), dropped points are left out of the frame they came in.
struct InputWarnings {
  size_t rejected_frames = 0;
  size_t dropped_points = 0;  // NaN or infinite coordinates
  size_t pose_jumps = 0;      // odometry jumps met (the state started afresh; storm and storm-ng)
  std::string last;           // the latest reason, for the log
};

/// Whether a frame's pose track moves (its samples differ by more than 1e-12).
bool track_moves(const PoseTrack& track);
/// The pose track's sample nearest a point's firing time; needs a non-empty track with dt > 0.
const Pose& pose_at_point(const Frame& frame, const FramePoint& p);

/// De-skews a frame: each point into the world frame through the sensor pose at its own firing
/// time (the nearest sample of the track, which is a millisecond apart; a still sensor or an empty
/// track uses T_world_sensor throughout). `origin` (optional) gets the sensor position per point.
void deskew(const Frame& frame, std::vector<Vec3>& world, std::vector<Vec3>* origin = nullptr);

/// Why a frame cannot be used (empty when it can): a stamp not after `last_stamp`, a non-finite
/// stamp, or a sensor pose that is not a rigid transform.
std::string frame_problem(const Frame& frame, double last_stamp);

}  // namespace storm::detector
