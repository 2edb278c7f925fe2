#pragma once
// Dynablox's ever-free integrator (Schmid et al. 2023, Sec. III-B; ever_free_integrator.cpp): on
// the blocks the TSDF integration touched since its last pass, (1) count how many frames in a row
// each voxel was occupied (a TSDF distance under the threshold, or a LiDAR point in it this frame;
// gaps of temporal_buffer frames allowed) and take ever-free back from a voxel occupied for
// counter_to_reset frames, and from its neighbours; (2) make ever-free every observed voxel that,
// with its whole neighbourhood, was observed and unoccupied for burn_in_period frames.
#include "detector/dynablox/config.hpp"
#include "detector/dynablox/tsdf_layer.hpp"

namespace storm::detector::dynablox {

class EverFreeIntegrator {
 public:
  EverFreeIntegrator(const EverFreeConfig& config, TsdfLayer& layer);
  /// The pass of frame `frame` (1, 2, ...); clears the blocks' `updated` flags.
  void update(int frame);

 private:
  void remove_ever_free(TsdfBlock& block, size_t linear, std::vector<Eigen::Vector3i>& deferred);
  [[nodiscard]] bool may_become_free(const TsdfBlock& block, size_t linear, int frame) const;
  EverFreeConfig config_;
  TsdfLayer& layer_;
  const std::vector<Eigen::Vector3i>& neighbours_;
  std::vector<long> inner_offsets_;  // linear offsets of the neighbours, for voxels off the block's faces
};

}  // namespace storm::detector::dynablox
