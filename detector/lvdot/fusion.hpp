#pragma once
// filterLVBBoxes: the depth branch's boxes (UV detector and DBSCAN, only where both find the same
// object) fused with the LiDAR's, then YOLO's person boxes marking and splitting them.
#include <vector>

#include <Eigen/Core>

#include "detector/lvdot/config.hpp"
#include "detector/lvdot/types.hpp"

namespace storm::detector::lvdot {

/// YOLO's person box as LV-DOT's node publishes it: the top-left corner (integer pixels) and
/// the size, in the colour image.
struct YoloBox {
  double x, y, size_x, size_y;
};

/// The colour camera YOLO ran on: intrinsics and pose (T_world_camera, optical frame).
struct ColorCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  SensorPose pose;
};

/// calBoxIOU: the original's 3D IoU (with ignore_zmin both bottoms are first raised to the
/// higher one), 0 when the boxes do not overlap on every axis.
double box_iou(const Box& a, const Box& b, bool ignore_zmin = false);

/// transformBBox: the axis-aligned box around a box's eight corners moved by (position,
/// orientation).
void transform_box(const Eigen::Vector3d& center, const Eigen::Vector3d& size, const Eigen::Vector3d& position,
                   const Eigen::Matrix3d& orientation, Eigen::Vector3d& new_center, Eigen::Vector3d& new_size);

/// The boxes tracking takes this tick; `visual` (optional) gets how many depth boxes both the UV
/// detector and DBSCAN found (the original's visualBBoxes_).
Detections fuse(const std::vector<Box>& uv, const Detections& db, const Detections& lidar,
                const std::vector<YoloBox>& yolo, const ColorCamera& color, const Config& config,
                size_t* visual = nullptr);

}  // namespace storm::detector::lvdot
