#pragma once
// lidarDetectionCB (lidarDetector.cpp and dynamicDetector::lidarDetect): the preprocessed cloud's
// DBSCAN clusters, each a box at the points' centroid with the points' extent, boxes larger than
// max_object_size dropped.
#include <vector>

#include <Eigen/Core>

#include "detector/lvdot/config.hpp"
#include "detector/lvdot/types.hpp"

namespace storm::detector::lvdot {

class LidarDetector {
 public:
  /// One timer tick's LiDAR detection on the latest cloud. An empty cloud leaves the last
  /// clusters as they were (the original returns before touching them).
  void detect(const std::vector<Eigen::Vector3f>& cloud, const Config& config);
  [[nodiscard]] const Detections& detections() const { return out_; }

 private:
  Detections out_;
};

}  // namespace storm::detector::lvdot
