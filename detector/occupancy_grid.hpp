#pragma once
// The temporal occupancy grid of STORM's MOS (paper, Sec. III-A.1, after Dynablox): a dense,
// fixed-resolution voxel grid in the world frame whose voxels keep a = {o, t_o, t_u, f}: whether
// occupied in the latest scan, since when occupied and since when unoccupied (the start of the
// current streaks), and whether the voxel counts as free space. Data only; the update rules are in
// MotionSegmenter.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace storm::detector {

struct GridConfig {
  double resolution = 0.2;  // m (the paper's 0.2 m)
  double radius = 11.0;     // m, horizontal half extent around the centre (the paper's 11 m)
  double z_min = -1.0;      // m, world z range
  double z_max = 4.0;
  /// Throws std::invalid_argument naming the field and what is allowed.
  void validate() const;
};

struct Voxel {
  float occupied_since = -1.f;  // t of the first scan of the current occupied streak (< 0: none)
  float free_since = -1.f;      // t of the first scan of the current free streak (< 0: none)
  uint8_t occupied = 0;         // o: occupied in the latest scan that observed it
  uint8_t free = 0;             // f: free space (unoccupied for at least tau_u)
};

class OccupancyGrid {
 public:
  /// A grid of `config` centred on `centre` (world frame).
  OccupancyGrid(const GridConfig& config, const Eigen::Vector3d& centre);

  [[nodiscard]] std::optional<size_t> index(const Eigen::Vector3d& p_world) const;
  [[nodiscard]] Eigen::Vector3i cell(const Eigen::Vector3d& p_world) const;  // may lie outside
  [[nodiscard]] bool inside(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  [[nodiscard]] size_t flat(const Eigen::Vector3i& c) const {
    return (static_cast<size_t>(c.z()) * static_cast<size_t>(dims_.y()) + static_cast<size_t>(c.y())) *
               static_cast<size_t>(dims_.x()) +
           static_cast<size_t>(c.x());
  }
  [[nodiscard]] Voxel& at(size_t i) { return voxels_[i]; }
  [[nodiscard]] const Voxel& at(size_t i) const { return voxels_[i]; }
  [[nodiscard]] const Eigen::Vector3i& dims() const { return dims_; }
  [[nodiscard]] const Eigen::Vector3d& origin() const { return origin_; }  // world corner of cell (0,0,0)
  [[nodiscard]] double resolution() const { return res_; }

 private:
  double res_;
  Eigen::Vector3d origin_;
  Eigen::Vector3i dims_;
  std::vector<Voxel> voxels_;
};

}  // namespace storm::detector
