#include "detector/dynablox/ever_free.hpp"

namespace storm::detector::dynablox {

EverFreeIntegrator::EverFreeIntegrator(const EverFreeConfig& c, TsdfLayer& layer)
    : config_(c), layer_(layer), neighbours_(neighbourhood(c.neighbor_connectivity)) {
  const long vps = layer.voxels_per_side();
  for (const auto& n : neighbours_) inner_offsets_.push_back(n.x() + vps * (n.y() + vps * n.z()));
}

namespace {
bool interior(const Eigen::Vector3i& l, int vps) { return (l.array() > 0).all() && (l.array() < vps - 1).all(); }
}  // namespace

void EverFreeIntegrator::remove_ever_free(TsdfBlock& blk, size_t linear, std::vector<Eigen::Vector3i>& deferred) {
  blk.voxels[linear].ever_free = false;
  const int vps = layer_.voxels_per_side();
  const Eigen::Vector3i l = layer_.local_index(linear);
  for (const auto& n : neighbours_) {
    const Eigen::Vector3i q = l + n;
    if ((q.array() >= 0).all() && (q.array() < vps).all()) {
      blk.voxels[static_cast<size_t>(q.x() + vps * (q.y() + vps * q.z()))].ever_free = false;  // now
    } else {
      deferred.push_back(blk.index * vps + q);  // another block: after every block's pass
    }
  }
}

bool EverFreeIntegrator::may_become_free(const TsdfBlock& blk, size_t linear, int frame) const {
  const int vps = layer_.voxels_per_side();
  const int recent = frame - config_.burn_in_period;
  const auto blocks = [&](const TsdfVoxel& n) { return n.weight < 1e-6f || n.last_occupied > recent; };
  const Eigen::Vector3i l = layer_.local_index(linear);
  if (interior(l, vps)) {
    for (const long off : inner_offsets_)
      if (blocks(blk.voxels[static_cast<size_t>(static_cast<long>(linear) + off)])) return false;
    return true;
  }
  const Eigen::Vector3i g = blk.index * vps + l;
  for (const auto& n : neighbours_) {
    const TsdfVoxel* v = layer_.voxel(g + n);
    if (!v || blocks(*v)) return false;  // a missing block is unobserved space
  }
  return true;
}

void EverFreeIntegrator::update(int t) {
  // (1) Occupancy counters; ever-free taken back from voxels occupied too long, and their neighbours.
  std::vector<Eigen::Vector3i> deferred;
  for (TsdfBlock& blk : layer_.blocks()) {
    if (!blk.updated) continue;
    for (size_t i = 0; i < blk.voxels.size(); ++i) {
      TsdfVoxel& v = blk.voxels[i];
      if (v.distance < static_cast<float>(config_.tsdf_occupancy_threshold) || v.last_lidar_occupied == t) {
        v.occ_counter = v.last_occupied >= t - config_.temporal_buffer ? v.occ_counter + 1 : 1;
        v.last_occupied = t;
      }
      if (v.occ_counter >= config_.counter_to_reset && v.ever_free) remove_ever_free(blk, i, deferred);
    }
  }
  for (const auto& g : deferred)
    if (TsdfVoxel* v = layer_.voxel(g)) v->ever_free = false;
  // (2) Observed voxels unoccupied for burn_in_period frames, with their neighbourhood, become ever-free.
  for (TsdfBlock& blk : layer_.blocks()) {
    if (!blk.updated) continue;
    for (size_t i = 0; i < blk.voxels.size(); ++i) {
      TsdfVoxel& v = blk.voxels[i];
      if (v.ever_free || v.weight <= 1e-6f || v.last_occupied > t - config_.burn_in_period) continue;
      if (may_become_free(blk, i, t)) v.ever_free = true;
    }
    blk.updated = false;
  }
}

}  // namespace storm::detector::dynablox
