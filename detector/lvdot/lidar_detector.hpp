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
  /// DBSCAN's id of the last cluster kept (the original's Cluster::cluster_id), 0 for none.
  [[nodiscard]] int last_cluster_id() const { return last_id_; }

 private:
  Detections out_;
  int last_id_ = 0;
};

}  // namespace storm::detector::lvdot
