#pragma once
// lidarPoseCB's preprocessing: the scan (LiDAR frame) cropped to +-10 m in x and y, thinned at
// random with probability exp(-d^2 / 2 sigma^2) of keeping a point at horizontal range d, moved
// into the world with the LiDAR pose the PREVIOUS callback stored, cut to the height band, and
// voxel-downsampled (PCL's VoxelGrid, leaf 0.1 m x 1.1 per round) while over the threshold.
#include <vector>

#include <Eigen/Core>

#include "detector/lvdot/config.hpp"
#include "detector/lvdot/rand.hpp"
#include "detector/lvdot/types.hpp"

namespace storm::detector::lvdot {

/// The cloud LiDAR detection clusters (world frame, float as PCL keeps it). `scan`: the scan's
/// finite points in the LiDAR frame, in the driver's order (the thinning draws one number per
/// point that passes the crop, in that order).
std::vector<Eigen::Vector3f> preprocess_cloud(const std::vector<Eigen::Vector3f>& scan, const SensorPose& lidar,
                                              const Config& config, GlibcRand& rng);

/// PCL's VoxelGrid (centroid per voxel, voxels in index order) with a cubic leaf, as the original
/// calls it; in place, as the original's `sor.filter(*downsampledCloud)` on its own input does.
void voxel_grid(std::vector<Eigen::Vector3f>& cloud, float leaf);

}  // namespace storm::detector::lvdot
