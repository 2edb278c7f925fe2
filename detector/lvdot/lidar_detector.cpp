// A LiDAR cluster as the original makes it: points in cluster order as floats, the centroid as
// PCL's compute3DCentroid sums it (float, in point order, then divided by the count), the widths
// as float max - min; the box's centre is the centroid (not the middle of the extent).
#include "detector/lvdot/lidar_detector.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "detector/lvdot/dbscan.hpp"

namespace storm::detector::lvdot {

void LidarDetector::detect(const std::vector<Eigen::Vector3f>& cloud, const Config& config) {
  if (cloud.empty()) return;
  const std::vector<int> label =
      dbscan(cloud, static_cast<float>(config.lidar_DBSCAN_epsilon), config.lidar_DBSCAN_min_points);
  int n = 0;
  for (const int l : label) n = std::max(n, l);
  std::vector<std::vector<Eigen::Vector3f>> members(static_cast<size_t>(n));
  for (size_t i = 0; i < cloud.size(); ++i)
    if (label[i] > 0) members[static_cast<size_t>(label[i] - 1)].push_back(cloud[i]);
  out_ = {};
  last_id_ = 0;
  for (size_t c = 0; c < members.size(); ++c) {
    const auto& m = members[c];
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
    for (const auto& p : m) {
      sum += p;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3f centroid = sum / static_cast<float>(m.size());
    Box b;
    b.x = centroid.x();
    b.y = centroid.y();
    b.z = centroid.z();
    b.x_width = hi.x() - lo.x();
    b.y_width = hi.y() - lo.y();
    b.z_width = hi.z() - lo.z();
    if (b.x_width > config.max_object_size[0] || b.y_width > config.max_object_size[1] ||
        b.z_width > config.max_object_size[2])
      continue;
    auto pts = std::make_shared<Points>();
    pts->reserve(m.size());
    for (const auto& p : m) pts->emplace_back(p.cast<double>());
    out_.boxes.push_back(b);
    out_.clusters.push_back(std::move(pts));
    out_.centers.push_back(centroid.cast<double>());
    last_id_ = static_cast<int>(c) + 1;
  }
}

}  // namespace storm::detector::lvdot
