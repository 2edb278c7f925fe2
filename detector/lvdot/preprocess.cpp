// lidarPoseCB (dynamicDetector.cpp) step by step, with the original's number types: PCL's float
// points, the crop and height limits as PassThrough's floats (inclusive), the range and keep
// probability in double from pow(), the draw as float(rand()) / float(RAND_MAX), the transform
// as PCL's double-precision SSE2 transformer sums it (translation first, then x, y, z terms).
// The only PCL header of the detector is here: the voxel grid is PCL's own.
#include "detector/lvdot/preprocess.hpp"

#include <cmath>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace storm::detector::lvdot {

namespace {

constexpr float kLidarRangeXY = 10.0F;  // the original's localLidarRange_ (x, y), not a parameter

// PCL's Transformer<double>::se3 (SSE2 build): t + x r0, + y r1, + z r2, rounded to float.
Eigen::Vector3f transform(const SensorPose& pose, const Eigen::Vector3f& p) {
  Eigen::Vector3f out;
  for (int r = 0; r < 3; ++r) {
    double acc = pose.position[r];
    acc = static_cast<double>(p.x()) * pose.orientation(r, 0) + acc;
    acc = static_cast<double>(p.y()) * pose.orientation(r, 1) + acc;
    acc = static_cast<double>(p.z()) * pose.orientation(r, 2) + acc;
    out[r] = static_cast<float>(acc);
  }
  return out;
}

}  // namespace

void voxel_grid(std::vector<Eigen::Vector3f>& cloud, float leaf) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>());
  in->reserve(cloud.size());
  for (const auto& p : cloud) in->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  cloud.clear();
  for (const auto& p : out.points) cloud.emplace_back(p.x, p.y, p.z);
}

std::vector<Eigen::Vector3f> preprocess_cloud(const std::vector<Eigen::Vector3f>& scan, const SensorPose& lidar,
                                              const Config& config, GlibcRand& rng) {
  const int sigma = config.gaussian_downsample_rate;
  const auto ground = static_cast<float>(config.ground_height), roof = static_cast<float>(config.roof_height);
  std::vector<Eigen::Vector3f> cloud;
  cloud.reserve(scan.size() / 2);
  for (const auto& pt : scan) {
    if (pt.x() < -kLidarRangeXY || pt.x() > kLidarRangeXY || pt.y() < -kLidarRangeXY || pt.y() > kLidarRangeXY)
      continue;
    const double dist = std::pow(std::pow(static_cast<double>(pt.x()), 2) + std::pow(static_cast<double>(pt.y()), 2), 0.5);
    const double p = std::exp(-(dist * dist) / (2 * sigma * sigma));
    const double r = static_cast<double>(static_cast<float>(rng.next()) / static_cast<float>(GlibcRand::kMax));
    if (!(r < p)) continue;
    const Eigen::Vector3f w = transform(lidar, pt);
    if (w.z() < ground || w.z() > roof) continue;
    cloud.push_back(w);
  }
  // The leaf starts at 0.1 and grows before each round, so the first round already uses 0.11.
  float leaf = 0.1F;
  while (static_cast<int>(cloud.size()) > config.downsample_threshold) {
    leaf = static_cast<float>(static_cast<double>(leaf * 1.1F));
    voxel_grid(cloud, leaf);
  }
  return cloud;
}

}  // namespace storm::detector::lvdot
