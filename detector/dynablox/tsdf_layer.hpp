#pragma once
// The map Dynablox works on: voxblox's TSDF layer, hashed blocks of voxels_per_side^3 voxels,
// each voxel carrying voxblox's TSDF (distance, weight) and the fields Dynablox adds for its
// ever-free bookkeeping (Schmid et al. 2023, Sec. III-B). Data only: the projective integrator,
// the ever-free integrator and the clustering update it (projective_integrator.hpp, ever_free.hpp,
// clustering.hpp).
//
// Indexing follows voxblox: world-aligned blocks of block_size = voxel_size x voxels_per_side,
// index = floor(x / size + 1e-6), voxel centres at (global index + 0.5) x voxel_size.
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace storm::detector::dynablox {

struct TsdfVoxel {
  float distance = 0.f;        // m, truncated signed distance (0 until observed)
  float weight = 0.f;          // 0: never observed
  int32_t last_occupied = 0;   // frame of the latest occupied observation (TSDF or LiDAR)
  int32_t last_lidar_occupied = -1;  // frame whose scan last had a point in the voxel
  int32_t occ_counter = 0;     // frames occupied in a row (gaps up to temporal_buffer allowed)
  bool ever_free = false;      // observed free, with its neighbourhood, for burn_in_period frames
  bool clustering_processed = false;
};

struct TsdfBlock {
  Eigen::Vector3i index;            // block index
  uint32_t serial = 0;              // its position in allocation order
  std::vector<TsdfVoxel> voxels;    // linear index x + vps * (y + vps * z)
  bool updated = false;             // integrated since the last ever-free pass (voxblox's kEsdf flag)
};

class TsdfLayer {
 public:
  TsdfLayer(float voxel_size, int voxels_per_side);

  [[nodiscard]] float voxel_size() const { return voxel_size_; }
  [[nodiscard]] int voxels_per_side() const { return vps_; }
  [[nodiscard]] float block_size() const { return block_size_; }

  /// Block index of a world point (voxblox's floor(x / block_size + 1e-6)).
  [[nodiscard]] Eigen::Vector3i block_index(const Eigen::Vector3f& p) const;
  /// Global voxel index of a world point within its block's grid, or false when the point's voxel
  /// index falls outside its block (voxblox skips such points: floating point at block borders).
  bool global_voxel_index(const Eigen::Vector3f& p, Eigen::Vector3i& global) const;
  /// Centre of a global voxel index, world frame.
  [[nodiscard]] Eigen::Vector3f voxel_center(const Eigen::Vector3i& global) const {
    return (global.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * voxel_size_;
  }

  /// The block, or nullptr when it is not allocated.
  [[nodiscard]] TsdfBlock* block(const Eigen::Vector3i& index);
  [[nodiscard]] const TsdfBlock* block(const Eigen::Vector3i& index) const;
  TsdfBlock& allocate(const Eigen::Vector3i& index);
  /// The voxel of a global index, or nullptr when its block is not allocated.
  [[nodiscard]] TsdfVoxel* voxel(const Eigen::Vector3i& global);
  [[nodiscard]] const TsdfVoxel* voxel(const Eigen::Vector3i& global) const;

  /// Splits a global voxel index into block index and linear index within the block.
  void split(const Eigen::Vector3i& global, Eigen::Vector3i& block, size_t& linear) const;
  [[nodiscard]] Eigen::Vector3i local_index(size_t linear) const {
    const int l = static_cast<int>(linear);
    return {l % vps_, (l / vps_) % vps_, l / (vps_ * vps_)};
  }
  [[nodiscard]] Eigen::Vector3i global_index(const TsdfBlock& b, size_t linear) const {
    return b.index * vps_ + local_index(linear);
  }

  [[nodiscard]] std::deque<TsdfBlock>& blocks() { return blocks_; }
  [[nodiscard]] const std::deque<TsdfBlock>& blocks() const { return blocks_; }

 private:
  static int64_t key(const Eigen::Vector3i& i) {
    constexpr int64_t kOff = 1 << 20;  // +-1 million blocks per axis
    return ((i.x() + kOff) << 42) | ((i.y() + kOff) << 21) | (i.z() + kOff);
  }
  float voxel_size_, block_size_;
  int vps_;
  std::deque<TsdfBlock> blocks_;                // in allocation order (deterministic, stable addresses)
  std::unordered_map<int64_t, size_t> lookup_;  // block key -> position in blocks_
};

/// Offsets of a voxel's 6-, 18- or 26-neighbourhood (faces; + edges; + corners), self excluded.
const std::vector<Eigen::Vector3i>& neighbourhood(int connectivity);

}  // namespace storm::detector::dynablox
