#pragma once
// LV-DOT as its authors' code runs it (Xu et al. 2025; Zhefan-Xu/LV-DOT at 449bf2c, package
// onboard_detector), stage by stage (detector/README.md, "LV-DOT"):
//   preprocess.cpp      lidarPoseCB: crop, random thinning, the previous pose, height band, voxel grid
//   lidar_detector.cpp  lidarDetectionCB: DBSCAN of the cloud, boxes, the size filter
//   depth_detector.cpp  detectionCB's depth branch: the depth image's DBSCAN and the UV detector
//   fusion.cpp          filterLVBBoxes: depth boxes with LiDAR boxes, then YOLO's person boxes
//   tracker.cpp         trackingCB: feature association, the Kalman filter, the histories
//   classifier.cpp      classificationCB: the point vote, consistency, force dynamic, size gate
// The four 30 Hz timers run after each scan, once per tick of their clock in the scan's period
// (3 per 10 Hz scan, 4 once in 33), in roscpp's firing order; the answer is the state after the
// scan's last tick. `lvdot-nc` runs the depth branch where frames carry a camera (the paper's
// LV-DOT without colour), `lvdot` YOLO's person boxes too; frames without a camera give the
// LiDAR path alone.
#include <cstdint>
#include <limits>
#include <vector>

#include "detector/frame.hpp"
#include "detector/lvdot/classifier.hpp"
#include "detector/lvdot/config.hpp"
#include "detector/lvdot/depth_detector.hpp"
#include "detector/lvdot/fusion.hpp"
#include "detector/lvdot/lidar_detector.hpp"
#include "detector/lvdot/rand.hpp"
#include "detector/lvdot/tracker.hpp"
#include "detector/storm_ng.hpp"
#include "detector/tracker.hpp"

namespace storm::detector::lvdot {

/// What the depth branch found, summed over ticks (the ROS node's topics of the same names).
struct DepthActivity {
  size_t ticks = 0, dbscan_bboxes = 0, uv_bboxes = 0, visual_bboxes = 0, lidar_bboxes = 0;
};

struct Use {
  bool depth = true;  // the depth image's branch, where a frame has a camera
  bool yolo = false;  // YOLO's person boxes (the colour image)
};

class Lvdot {
 public:
  explicit Lvdot(const Config& config = {}, Use use = {});
  /// The dynamic boxes after the scan's ticks: position (the filter's x, y; the detection's z),
  /// the filter's velocity, the box around it.
  std::vector<detector::Track> process(const Frame& frame);
  /// preprocess: the cloud (crop, thinning, voxel grid) and the camera's messages; mos: the depth
  /// branch; clustering: the LiDAR DBSCAN; fusion: filterLVBBoxes, tracking and classification.
  [[nodiscard]] const StageTimes& last_times() const { return times_; }
  [[nodiscard]] const InputWarnings& warnings() const { return warnings_; }
  [[nodiscard]] size_t ticks() const { return activity_.ticks; }
  [[nodiscard]] const DepthActivity& depth_activity() const { return activity_; }
  [[nodiscard]] const std::vector<Eigen::Vector3f>& cloud() const { return cloud_; }

 private:
  void take_scan(const Frame& frame);
  void take_camera(const CameraObservation& cam);
  void tick(bool first_of_scan);
  Config config_;
  Use use_;
  GlibcRand rng_;
  Eigen::Matrix4d body_to_lidar_;
  SensorPose lidar_;             // positionLidar_ / orientationLidar_: used by the NEXT scan
  Eigen::Vector3d robot_ = Eigen::Vector3d::Zero();  // position_ (the body)
  bool has_cloud_ = false;        // a scan came: the stored pose is set, the cloud exists
  std::vector<Eigen::Vector3f> cloud_;
  DepthImage depth_;
  SensorPose camera_;
  std::vector<YoloBox> yolo_;
  ColorCamera color_;
  LidarDetector lidar_detector_;
  DepthDetector depth_detector_;
  Detections filtered_;
  bool new_detect_ = false;
  BoxTracker tracker_;
  Classifier classifier_;
  std::vector<DynamicBox> dynamic_;
  double next_tick_ = std::numeric_limits<double>::quiet_NaN();
  double last_stamp_ = -std::numeric_limits<double>::infinity();
  DepthActivity activity_;
  StageTimes times_;
  InputWarnings warnings_;
};

}  // namespace storm::detector::lvdot
