#include "detector/dynablox/projective_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace storm::detector::dynablox {

namespace {
constexpr float kFloatEpsilon = 1e-6f;

// The altitude row and azimuth column of a unit bearing, in voxblox's conventions: row 0 at the
// top of the field of view, azimuth growing clockwise seen from above (from x towards -y).
template <typename T>
bool to_image(const Eigen::Vector3f& b, int rows, int cols, double fov, T& h, T& w) {
  const double altitude = std::asin(static_cast<double>(b.z()));
  h = static_cast<T>((rows - 1.0) * (0.5 - altitude / fov));
  if (h < 0 || static_cast<T>(rows - 1) < h) return false;
  double azimuth = std::atan2(-static_cast<double>(b.y()), static_cast<double>(b.x()));
  if (azimuth < 0) azimuth += 2.0 * M_PI;
  w = static_cast<T>(cols * azimuth / (2.0 * M_PI));
  if (w < 0) w += static_cast<T>(cols);
  return 0 < w && w < static_cast<T>(cols - 1);
}

// Every unit cell a segment between two points (in cell units) crosses, both ends included.
template <typename Visit>
void cells_on_segment(const Eigen::Vector3f& a, const Eigen::Vector3f& b, Visit&& visit) {
  Eigen::Vector3i c = (a + Eigen::Vector3f::Constant(kFloatEpsilon)).array().floor().cast<int>();
  const Eigen::Vector3i e = (b + Eigen::Vector3f::Constant(kFloatEpsilon)).array().floor().cast<int>();
  const Eigen::Vector3f d = b - a;
  int step[3];
  float t_max[3], t_delta[3];
  for (int k = 0; k < 3; ++k) {
    step[k] = e[k] > c[k] ? 1 : (e[k] < c[k] ? -1 : 0);
    if (step[k] == 0 || d[k] == 0.f) {
      t_max[k] = t_delta[k] = std::numeric_limits<float>::infinity();
    } else {
      const float boundary = static_cast<float>(c[k] + (step[k] > 0 ? 1 : 0));
      t_max[k] = (boundary - a[k]) / d[k];
      t_delta[k] = static_cast<float>(step[k]) / d[k];
    }
  }
  int left = (e - c).cwiseAbs().sum();
  visit(c);
  while (left-- > 0) {
    int k = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (c[k] == e[k]) {  // rounding: step along an axis that still has cells to go
      k = c[0] != e[0] ? 0 : (c[1] != e[1] ? 1 : 2);
    }
    c[k] += step[k];
    t_max[k] += t_delta[k];
    visit(c);
  }
}

int64_t block_key(const Eigen::Vector3i& i) {
  constexpr int64_t kOff = 1 << 20;
  return ((i.x() + kOff) << 42) | ((i.y() + kOff) << 21) | (i.z() + kOff);
}
}  // namespace

ProjectiveIntegrator::ProjectiveIntegrator(const TsdfConfig& c, TsdfLayer& layer)
    : config_(c),
      layer_(layer),
      rows_(c.vertical_resolution),
      cols_(c.horizontal_resolution),
      fov_rad_(static_cast<float>(c.vertical_fov * M_PI / 180.0)),
      trunc_(static_cast<float>(c.truncation_distance)),
      min_ray_(static_cast<float>(c.min_ray_length)),
      max_ray_(static_cast<float>(c.max_ray_length)),
      max_weight_(static_cast<float>(c.max_weight)),
      // How many rays cross a voxel at unit distance: the image's angular density times the
      // voxel's size, horizontally and vertically (voxblox's observation weight, / distance^2).
      rays_per_distance_squared_(static_cast<float>(c.voxel_size * c.horizontal_resolution / (2 * M_PI) *
                                                    c.voxel_size * c.vertical_resolution /
                                                    (c.vertical_fov * M_PI / 180.0))),
      image_(static_cast<size_t>(rows_) * static_cast<size_t>(cols_), 0.f) {}

bool ProjectiveIntegrator::bearing_to_image(const Eigen::Vector3f& b, int& h, int& w) const {
  return to_image(b, rows_, cols_, fov_rad_, h, w);
}
bool ProjectiveIntegrator::bearing_to_image(const Eigen::Vector3f& b, float& h, float& w) const {
  return to_image(b, rows_, cols_, fov_rad_, h, w);
}

ProjectiveIntegrator::Projection ProjectiveIntegrator::project(const Eigen::Vector3f& t_C) const {
  Projection p;
  const float dv = t_C.norm();
  if (dv < min_ray_ || dv > max_ray_) return p;
  float h, w;
  if (!bearing_to_image(t_C / dv, h, w)) return p;
  const float hf = std::floor(h), wf = std::floor(w);
  p.h = static_cast<int16_t>(hf);
  p.w = static_cast<int16_t>(wf);
  p.dh = h - hf;
  p.dw = w - wf;
  p.distance = dv;
  // How many rays cross the voxel: the image's angular density times its size (voxblox's weight).
  p.weight = rays_per_distance_squared_ / (dv * dv);
  return p;
}

float ProjectiveIntegrator::interpolate(const Projection& p) const {
  // kAdaptive: bilinear where the 2 x 2 pixels around the projection have returns, the nearest of
  // them where it is much nearer than the bilinear value (an edge: the safe choice), pixels
  // without a return (0) left out; 0 when none has one.
  const float dh = p.dh, dw = p.dw;
  const int hi = p.h, wi = p.w;
  const float tl = pixel(hi, wi), tr = pixel(hi, wi + 1), bl = pixel(hi + 1, wi), br = pixel(hi + 1, wi + 1);
  const auto column = [&](float top, float bottom, float& bilinear, float& nearest) {
    if (top < min_ray_) {
      bilinear = nearest = bottom;
    } else if (bottom < min_ray_) {
      bilinear = nearest = top;
    } else {
      nearest = std::min(top, bottom);
      bilinear = (1 - dh) * top + dh * bottom;
    }
  };
  float bil_l, min_l, bil_r, min_r;
  column(tl, bl, bil_l, min_l);
  column(tr, br, bil_r, min_r);
  const auto combine = [&](float l, float r, bool blend) {
    if (l < min_ray_) return r < min_ray_ ? 0.f : r;
    if (r < min_ray_) return l;
    return blend ? (1 - dw) * l + dw * r : std::min(l, r);
  };
  const float bilinear = combine(bil_l, bil_r, true);
  const float nearest = combine(min_l, min_r, false);
  return nearest + 0.5f * trunc_ < bilinear ? nearest : bilinear;
}

void ProjectiveIntegrator::update_voxel(const Projection& p, TsdfVoxel& v) const {
  if (p.h < 0) return;
  const float sdf = interpolate(p) - p.distance;
  if (sdf < -trunc_) return;  // far behind the surface, or no return there (range 0)
  // Carving: everything in front of the surface is updated, up to the sensor.
  float weight = p.weight;
  const float dropoff = static_cast<float>(config_.voxel_size);
  if (config_.use_weight_dropoff && sdf < -dropoff)
    weight = std::max(0.f, weight * (trunc_ + sdf) / (trunc_ - dropoff));
  const float total = v.weight + weight;
  if (!(total > 0.f)) return;  // voxblox divides by it: a zero-weight update of a fresh voxel
  v.distance = (v.distance * v.weight + std::min(trunc_, sdf) * weight) / total;
  v.weight = std::min(total, max_weight_);
}

void ProjectiveIntegrator::integrate(const Eigen::Isometry3f& T_G_C, const std::vector<Eigen::Vector3f>& points_C) {
  std::fill(image_.begin(), image_.end(), 0.f);
  const float block_inv = 1.f / layer_.block_size();
  const Eigen::Vector3f sensor_scaled = T_G_C.translation() * block_inv;
  std::vector<int64_t> keys;
  touched_.clear();
  for (const Eigen::Vector3f& p : points_C) {
    const float d = p.norm();
    if (!(std::abs(d) >= kFloatEpsilon) || !std::isfinite(d)) continue;
    const Eigen::Vector3f b = p / d;
    int h, w;
    if (!bearing_to_image(b, h, w)) continue;
    float& px = image_[static_cast<size_t>(h) * static_cast<size_t>(cols_) + static_cast<size_t>(w)];
    px = px < kFloatEpsilon ? d : std::min(px, d);
    if (min_ray_ <= d && d <= max_ray_) {
      const Eigen::Vector3f end_scaled = (T_G_C * (b * (d + trunc_))) * block_inv;
      cells_on_segment(end_scaled, sensor_scaled, [&](const Eigen::Vector3i& c) {
        const int64_t k = block_key(c);
        if (keys.empty() || keys.back() != k) {  // consecutive duplicates are common: skip them here
          keys.push_back(k);
          touched_.push_back(c);
        }
      });
    }
  }
  // Unique blocks, in a fixed order.
  std::vector<size_t> order(keys.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return keys[a] < keys[b]; });
  if (T_G_C.matrix() != cached_pose_) {
    cached_pose_ = T_G_C.matrix();
    for (auto& c : cache_) c.clear();
  }
  const Eigen::Matrix3f R_C_G = T_G_C.linear().transpose();
  const Eigen::Vector3f t_G_C = T_G_C.translation();
  const int vps = layer_.voxels_per_side();
  const float vs = layer_.voxel_size();
  for (size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && keys[order[i]] == keys[order[i - 1]]) continue;
    TsdfBlock& blk = layer_.allocate(touched_[order[i]]);
    blk.updated = true;
    if (cache_.size() <= blk.serial) cache_.resize(blk.serial + 1);
    std::vector<Projection>& proj = cache_[blk.serial];
    if (proj.empty()) {
      proj.resize(blk.voxels.size());
      const Eigen::Vector3f origin = blk.index.cast<float>() * layer_.block_size();
      size_t linear = 0;
      for (int z = 0; z < vps; ++z)
        for (int y = 0; y < vps; ++y)
          for (int x = 0; x < vps; ++x, ++linear) {
            const Eigen::Vector3f c =
                origin + (Eigen::Vector3i(x, y, z).cast<float>() + Eigen::Vector3f::Constant(0.5f)) * vs;
            proj[linear] = project(R_C_G * (c - t_G_C));
          }
    }
    for (size_t linear = 0; linear < proj.size(); ++linear) update_voxel(proj[linear], blk.voxels[linear]);
  }
}

}  // namespace storm::detector::dynablox
