#include "detector/occupancy_grid.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::detector {

void GridConfig::validate() const {
  if (!(resolution >= 0.02 && resolution <= 2.0))
    throw std::invalid_argument(fmt::format("grid.resolution = {}: allowed 0.02 .. 2 m", resolution));
  if (!(radius > resolution && radius <= 100.0))
    throw std::invalid_argument(
        fmt::format("grid.radius = {}: allowed above the resolution, up to 100 m", radius));
  if (!(z_max > z_min + resolution))
    throw std::invalid_argument(
        fmt::format("grid.z_min = {}, z_max = {}: z_max must exceed z_min by a voxel", z_min, z_max));
}

OccupancyGrid::OccupancyGrid(const GridConfig& config, const Eigen::Vector3d& centre)
    : res_(config.resolution) {
  config.validate();
  const int nxy = static_cast<int>(std::ceil(2 * config.radius / res_));
  const int nz = static_cast<int>(std::ceil((config.z_max - config.z_min) / res_));
  dims_ = Eigen::Vector3i(nxy, nxy, nz);
  origin_ = Eigen::Vector3d(centre.x() - 0.5 * nxy * res_, centre.y() - 0.5 * nxy * res_, config.z_min);
  voxels_.resize(static_cast<size_t>(nxy) * static_cast<size_t>(nxy) * static_cast<size_t>(nz));
}

Eigen::Vector3i OccupancyGrid::cell(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = (p - origin_) / res_;
  return {static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
          static_cast<int>(std::floor(u.z()))};
}

std::optional<size_t> OccupancyGrid::index(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i c = cell(p);
  if (!inside(c)) return std::nullopt;
  return flat(c);
}

}  // namespace storm::detector
