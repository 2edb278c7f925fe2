#include "detector/dynablox/tsdf_layer.hpp"

#include <cmath>

namespace storm::detector::dynablox {

namespace {
constexpr float kCoordinateEpsilon = 1e-6f;  // voxblox's
Eigen::Vector3i grid_index(const Eigen::Vector3f& p, float size_inv) {
  return (p * size_inv + Eigen::Vector3f::Constant(kCoordinateEpsilon)).array().floor().cast<int>();
}
int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
}  // namespace

TsdfLayer::TsdfLayer(float voxel_size, int voxels_per_side)
    : voxel_size_(voxel_size), block_size_(voxel_size * static_cast<float>(voxels_per_side)), vps_(voxels_per_side) {}

Eigen::Vector3i TsdfLayer::block_index(const Eigen::Vector3f& p) const { return grid_index(p, 1.f / block_size_); }

bool TsdfLayer::global_voxel_index(const Eigen::Vector3f& p, Eigen::Vector3i& global) const {
  const Eigen::Vector3i b = block_index(p);
  const Eigen::Vector3f origin = b.cast<float>() * block_size_;
  const Eigen::Vector3i local = grid_index(p - origin, 1.f / voxel_size_);
  if ((local.array() < 0).any() || (local.array() >= vps_).any()) return false;
  global = b * vps_ + local;
  return true;
}

TsdfBlock* TsdfLayer::block(const Eigen::Vector3i& index) {
  const auto it = lookup_.find(key(index));
  return it == lookup_.end() ? nullptr : &blocks_[it->second];
}

const TsdfBlock* TsdfLayer::block(const Eigen::Vector3i& index) const {
  const auto it = lookup_.find(key(index));
  return it == lookup_.end() ? nullptr : &blocks_[it->second];
}

TsdfBlock& TsdfLayer::allocate(const Eigen::Vector3i& index) {
  const auto [it, fresh] = lookup_.emplace(key(index), blocks_.size());
  if (fresh) {
    blocks_.emplace_back();
    blocks_.back().index = index;
    blocks_.back().serial = static_cast<uint32_t>(blocks_.size() - 1);
    blocks_.back().voxels.resize(static_cast<size_t>(vps_) * static_cast<size_t>(vps_) * static_cast<size_t>(vps_));
  }
  return blocks_[it->second];
}

void TsdfLayer::split(const Eigen::Vector3i& g, Eigen::Vector3i& b, size_t& linear) const {
  b = {floor_div(g.x(), vps_), floor_div(g.y(), vps_), floor_div(g.z(), vps_)};
  const Eigen::Vector3i l = g - b * vps_;
  linear = static_cast<size_t>(l.x() + vps_ * (l.y() + vps_ * l.z()));
}

TsdfVoxel* TsdfLayer::voxel(const Eigen::Vector3i& global) {
  Eigen::Vector3i b;
  size_t linear = 0;
  split(global, b, linear);
  TsdfBlock* blk = block(b);
  return blk ? &blk->voxels[linear] : nullptr;
}

const TsdfVoxel* TsdfLayer::voxel(const Eigen::Vector3i& global) const {
  Eigen::Vector3i b;
  size_t linear = 0;
  split(global, b, linear);
  const TsdfBlock* blk = block(b);
  return blk ? &blk->voxels[linear] : nullptr;
}

const std::vector<Eigen::Vector3i>& neighbourhood(int connectivity) {
  static const auto make = [](int conn) {
    std::vector<Eigen::Vector3i> out;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
          if (n == 0) continue;
          if ((conn == 6 && n > 1) || (conn == 18 && n > 2)) continue;
          out.emplace_back(dx, dy, dz);
        }
    return out;
  };
  static const std::vector<Eigen::Vector3i> n6 = make(6), n18 = make(18), n26 = make(26);
  return connectivity == 6 ? n6 : connectivity == 18 ? n18 : n26;
}

}  // namespace storm::detector::dynablox
