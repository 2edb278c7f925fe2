// projectDepthImage, voxelFilter, filterPoints, clusterPointsAndBBoxes and uvDetect with
// transformUVBBoxes, as the original runs them. Kept:
// - a pixel nearer than depth_min_value is skipped without moving the row pointer, so the rest of
//   that row is read one step behind its column (u and the pixel read part ways);
// - no depth (0) and depth beyond depth_max_value become depth_max_value + 0.1 m (then filtered);
// - the voxel of a point is addressed as the original computes it (an index of 100 on an axis
//   spills into the next row of voxels); an address past the last voxel, where the original
//   writes past its array (the crash the ROS peer met: ../shared/peers/lvdot/ros/README.md), is
//   left out;
// - a voxel's point is its voxel_occupied_thresh-th point, not a mean;
// - the DBSCAN points are floats, the boxes' x and y widths at least 0.1 m.
#include "detector/lvdot/depth_detector.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <opencv2/core.hpp>

#include "detector/lvdot/dbscan.hpp"
#include "detector/lvdot/fusion.hpp"
#include "detector/lvdot/uv_detector.hpp"

namespace storm::detector::lvdot {

namespace {

const Eigen::Vector3d kSensorRange(5.0, 5.0, 5.0);  // the original's localSensorRange_, not a parameter
constexpr double kVoxel = 0.1;

Detections dbscan_boxes(const Points& pts, const Config& config) {
  std::vector<Eigen::Vector3f> fp;
  fp.reserve(pts.size());
  for (const auto& p : pts) fp.emplace_back(static_cast<float>(p(0)), static_cast<float>(p(1)), static_cast<float>(p(2)));
  const std::vector<int> label =
      dbscan(fp, static_cast<float>(config.dbscan_search_range_epsilon), config.dbscan_min_points_cluster);
  int n = 0;
  for (const int l : label) n = std::max(n, l);
  std::vector<Points> members(static_cast<size_t>(n));
  for (size_t i = 0; i < fp.size(); ++i)
    if (label[i] > 0) members[static_cast<size_t>(label[i] - 1)].push_back(fp[i].cast<double>());
  Detections out;
  for (auto& m : members) {
    Eigen::Vector3d lo = m[0], hi = m[0];
    for (const auto& p : m) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    Box b;
    b.x = (hi(0) + lo(0)) / 2.0;
    b.y = (hi(1) + lo(1)) / 2.0;
    b.z = (hi(2) + lo(2)) / 2.0;
    b.x_width = (hi(0) - lo(0)) > 0.1 ? (hi(0) - lo(0)) : 0.1;
    b.y_width = (hi(1) - lo(1)) > 0.1 ? (hi(1) - lo(1)) : 0.1;
    b.z_width = hi(2) - lo(2);
    if (b.x_width > config.max_object_size[0] || b.y_width > config.max_object_size[1] ||
        b.z_width > config.max_object_size[2])
      continue;
    Eigen::Vector3d c(0, 0, 0);  // calcPcFeat: each coordinate divided by the count, then summed
    const int np = static_cast<int>(m.size());
    for (const auto& p : m) {
      c(0) += p(0) / np;
      c(1) += p(1) / np;
      c(2) += p(2) / np;
    }
    out.boxes.push_back(b);
    out.centers.push_back(c);
    out.clusters.push_back(std::make_shared<Points>(std::move(m)));
  }
  return out;
}

}  // namespace

// projectDepthImage: the sampled pixels in the world, with their depths.
void DepthDetector::project(const DepthImage& img, const SensorPose& camera, const Config& config) {
  const double raycast = config.depth_max_value;
  const int margin = config.depth_filter_margin, skip = config.depth_skip_pixel;
  Points& proj = proj_;
  std::vector<double>& depths = depths_;
  proj.clear();
  depths.clear();
  if (!img.empty()) {
    const double inv_factor = 1.0 / config.depth_scale_factor, inv_fx = 1.0 / img.fx, inv_fy = 1.0 / img.fy;
    for (int v = margin; v < img.height - margin; v += skip) {
      size_t at = static_cast<size_t>(v) * static_cast<size_t>(img.width) + static_cast<size_t>(margin);
      for (int u = margin; u < img.width - margin; u += skip) {
        const uint16_t raw = img.data[at];
        double depth = raw * inv_factor;
        if (raw == 0)
          depth = raycast + 0.1;
        else if (depth < config.depth_min_value)
          continue;  // the pixel pointer stays
        else if (depth > config.depth_max_value)
          depth = raycast + 0.1;
        at += static_cast<size_t>(skip);
        Eigen::Vector3d pc;
        pc(0) = (u - img.cx) * depth * inv_fx;
        pc(1) = (v - img.cy) * depth * inv_fy;
        pc(2) = depth;
        proj.push_back(camera.orientation * pc + camera.position);
        depths.push_back(depth);
      }
    }
  }
}

// voxelFilter, then filterPoints: a voxel's voxel_occupied_thresh-th point in the height band.
Points DepthDetector::voxel_filter(const Eigen::Vector3d& robot, const Config& config) {
  const double raycast = config.depth_max_value;
  const Points& proj = proj_;
  const std::vector<double>& depths = depths_;
  const int nx = static_cast<int>(std::ceil(2 * kSensorRange(0) / kVoxel)),
            ny = static_cast<int>(std::ceil(2 * kSensorRange(1) / kVoxel)),
            nz = static_cast<int>(std::ceil(2 * kSensorRange(2) / kVoxel));
  const int64_t total = int64_t{nx} * ny * nz;
  Points points;
  if (!proj.empty()) {
    count_.resize(static_cast<size_t>(total), 0);
    for (size_t i = 0; i < proj.size(); ++i) {
      const Eigen::Vector3d& p = proj[i];
      const bool in = p(0) >= robot(0) - kSensorRange(0) && p(0) <= robot(0) + kSensorRange(0) &&
                      p(1) >= robot(1) - kSensorRange(1) && p(1) <= robot(1) + kSensorRange(1) &&
                      p(2) >= robot(2) - kSensorRange(2) && p(2) <= robot(2) + kSensorRange(2);
      if (!in || !(p(2) >= config.ground_height) || !(depths[i] <= raycast)) continue;
      const double ix = std::floor((p(0) - robot(0) + kSensorRange(0)) / kVoxel);
      const double iy = std::floor((p(1) - robot(1) + kSensorRange(1)) / kVoxel);
      const double iz = std::floor((p(2) - robot(2) + kSensorRange(2)) / kVoxel);
      const auto address = static_cast<int64_t>(ix * std::ceil(2 * kSensorRange(1) / kVoxel) *
                                                    std::ceil(2 * kSensorRange(2) / kVoxel) +
                                                iy * std::ceil(2 * kSensorRange(2) / kVoxel) + iz);
      if (address < 0 || address >= total) continue;  // the original writes out of bounds here
      int& count = count_[static_cast<size_t>(address)];
      if (count == 0) touched_.push_back(address);
      if (++count == config.voxel_occupied_thresh &&
          p.z() <= config.roof_height && p.z() >= config.ground_height)
        points.push_back(p);
    }
    for (const int64_t a : touched_) count_[static_cast<size_t>(a)] = 0;
    touched_.clear();
  }
  return points;
}

void DepthDetector::detect(const DepthImage& img, const SensorPose& camera, const Eigen::Vector3d& robot,
                           const Config& config) {
  DepthOutput& out = out_;
  const double raycast = config.depth_max_value;
  project(img, camera, config);
  out.db = dbscan_boxes(voxel_filter(robot, config), config);
  // uvDetect, then transformUVBBoxes
  if (!img.empty()) {
    const cv::Mat depth(img.height, img.width, CV_16UC1, const_cast<uint16_t*>(img.data.data()));
    UvParams params;
    params.fx = static_cast<float>(img.fx);
    params.fy = static_cast<float>(img.fy);
    params.px = static_cast<float>(img.cx);
    params.py = static_cast<float>(img.cy);
    params.depth_scale = config.depth_scale_factor;
    params.max_dist = static_cast<int>(raycast * 1000);
    out.uv.clear();
    for (const UvBox& u : uv_detect(depth, params)) {
      Eigen::Vector3d c, s;
      transform_box({u.x, u.y, u.z}, {u.x_width, u.y_width, u.z_width}, camera.position, camera.orientation, c, s);
      Box b;
      b.x = c(0);
      b.y = c(1);
      b.z = c(2);
      b.x_width = s(0);
      b.y_width = s(1);
      b.z_width = s(2);
      out.uv.push_back(b);
    }
  }
}

}  // namespace storm::detector::lvdot
