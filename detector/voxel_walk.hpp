#pragma once
// Amanatides & Woo's voxel traversal: every voxel of the grid that the segment from -> to crosses,
// in order, as flat indices; the walk starts in the grid and stops where the segment leaves it.
// Hand-written: it walks our own grid's flat indices with no allocation per ray. PCL's nearest
// equivalent, VoxelGridOcclusionEstimation::occlusionEstimation (a ray into its own voxel grid,
// the voxels returned in a vector) took 21.7 ms against this walk's 5.8 ms for the 20,000 rays of
// a humans_31 scan (tests/bench/compare_pcl.cpp, one thread).
#include <cmath>
#include <cstdlib>
#include <limits>

#include "detector/occupancy_grid.hpp"

namespace storm::detector {

template <typename Visit>
void walk_voxels(const OccupancyGrid& g, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                 Visit&& visit) {
  const double res = g.resolution();
  const Eigen::Vector3d d = to - from;
  Eigen::Vector3i c = g.cell(from);
  if (!g.inside(c)) return;
  const Eigen::Vector3i end = g.cell(to);
  const Eigen::Vector3i dims = g.dims();
  const long stride[3] = {1, dims.x(), static_cast<long>(dims.x()) * dims.y()};
  int step[3];
  long dflat[3];
  double t_max[3], t_delta[3];
  int left[3];  // steps left along each axis before reaching the end cell
  for (int k = 0; k < 3; ++k) {
    step[k] = d[k] > 0 ? 1 : (d[k] < 0 ? -1 : 0);
    dflat[k] = step[k] * stride[k];
    left[k] = std::abs(end[k] - c[k]);
    if (step[k] == 0) {
      t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = g.origin()[k] + (c[k] + (step[k] > 0 ? 1 : 0)) * res;
      t_max[k] = (boundary - from[k]) / d[k];
      t_delta[k] = res / std::abs(d[k]);
    }
  }
  auto i = static_cast<long>(g.flat(c));
  for (int guard = 0; guard < 1 << 16; ++guard) {
    visit(static_cast<size_t>(i));
    const int k = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[k] > 1.0 || left[k] == 0) break;  // past the segment's end
    c[k] += step[k];
    if (c[k] < 0 || c[k] >= dims[k]) break;  // left the grid
    --left[k];
    i += dflat[k];
    t_max[k] += t_delta[k];
  }
}

}  // namespace storm::detector
