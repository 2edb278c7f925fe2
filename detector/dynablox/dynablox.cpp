#include "detector/dynablox/dynablox.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

namespace storm::detector::dynablox {

void Config::validate() const {
  const auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  const auto& t = tsdf;
  need(t.voxel_size >= 0.02 && t.voxel_size <= 2, fmt::format("tsdf.voxel_size = {}: allowed 0.02 .. 2 m", t.voxel_size));
  need(t.voxels_per_side >= 2 && t.voxels_per_side <= 64,
       fmt::format("tsdf.voxels_per_side = {}: allowed 2 .. 64", t.voxels_per_side));
  need(t.truncation_distance > 0 && t.truncation_distance <= 10,
       fmt::format("tsdf.truncation_distance = {}: allowed (0, 10] m", t.truncation_distance));
  need(t.max_weight > 0 && t.max_weight <= 1e9, fmt::format("tsdf.max_weight = {}: allowed (0, 1e9]", t.max_weight));
  need(t.min_ray_length >= 0 && t.max_ray_length > t.min_ray_length && t.max_ray_length <= 1000,
       fmt::format("tsdf.min_ray_length = {}, max_ray_length = {}: need 0 <= min < max <= 1000 m", t.min_ray_length,
                   t.max_ray_length));
  need(t.horizontal_resolution >= 4 && t.horizontal_resolution <= 100000,
       fmt::format("tsdf.horizontal_resolution = {}: allowed 4 .. 100000", t.horizontal_resolution));
  need(t.vertical_resolution >= 2 && t.vertical_resolution <= 100000,
       fmt::format("tsdf.vertical_resolution = {}: allowed 2 .. 100000", t.vertical_resolution));
  need(t.vertical_fov > 0 && t.vertical_fov <= 180, fmt::format("tsdf.vertical_fov = {}: allowed (0, 180] deg", t.vertical_fov));
  const auto& e = ever_free;
  need(e.counter_to_reset >= 1, fmt::format("ever_free.counter_to_reset = {}: allowed >= 1", e.counter_to_reset));
  need(e.temporal_buffer >= 0, fmt::format("ever_free.temporal_buffer = {}: allowed >= 0", e.temporal_buffer));
  need(e.burn_in_period >= 0, fmt::format("ever_free.burn_in_period = {}: allowed >= 0", e.burn_in_period));
  need(std::isfinite(e.tsdf_occupancy_threshold),
       fmt::format("ever_free.tsdf_occupancy_threshold = {}: must be a number", e.tsdf_occupancy_threshold));
  const auto conn = [](int c) { return c == 6 || c == 18 || c == 26; };
  need(conn(e.neighbor_connectivity),
       fmt::format("ever_free.neighbor_connectivity = {}: allowed 6, 18, 26", e.neighbor_connectivity));
  const auto& c = clustering;
  need(c.min_cluster_size >= 0 && c.max_cluster_size > c.min_cluster_size,
       fmt::format("clustering.min_cluster_size = {}, max_cluster_size = {}: need 0 <= min < max", c.min_cluster_size,
                   c.max_cluster_size));
  need(c.min_extent >= 0 && c.max_extent > c.min_extent,
       fmt::format("clustering.min_extent = {}, max_extent = {}: need 0 <= min < max", c.min_extent, c.max_extent));
  need(c.min_cluster_separation >= 0 && c.min_cluster_separation <= 10,
       fmt::format("clustering.min_cluster_separation = {}: allowed 0 .. 10 m", c.min_cluster_separation));
  need(conn(c.neighbor_connectivity),
       fmt::format("clustering.neighbor_connectivity = {}: allowed 6, 18, 26", c.neighbor_connectivity));
  need(tracking.min_track_duration >= 0,
       fmt::format("tracking.min_track_duration = {}: allowed >= 0", tracking.min_track_duration));
  need(tracking.max_tracking_distance >= 0 && tracking.max_tracking_distance <= 100,
       fmt::format("tracking.max_tracking_distance = {}: allowed 0 .. 100 m", tracking.max_tracking_distance));
}

namespace {
const Config& checked(const Config& c) {
  c.validate();
  return c;
}
using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
}  // namespace

Dynablox::Dynablox(const Config& config)
    : config_(checked(config)),
      layer_(static_cast<float>(config.tsdf.voxel_size), config.tsdf.voxels_per_side),
      tsdf_(config.tsdf, layer_),
      ever_free_(config.ever_free, layer_) {}

void Dynablox::track(std::vector<Cluster>& clusters, const std::vector<Eigen::Vector3f>& cloud) {
  // tracking.cpp: greedy, globally nearest pair first (the first of equal ones), within
  // max_tracking_distance; the others take the lowest ids not reused.
  std::vector<Eigen::Vector3f> centroids;
  for (const auto& cl : clusters) {
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (const uint32_t i : cl.points) c += cloud[i];
    centroids.push_back(c / static_cast<float>(cl.points.size()));
  }
  std::vector<bool> prev_used(prev_centroids_.size(), false), cur_used(clusters.size(), false);
  std::unordered_set<int> reused;
  const auto gate = static_cast<float>(config_.tracking.max_tracking_distance);
  while (true) {
    float best = std::numeric_limits<float>::max();
    size_t bp = 0, bc = 0;
    for (size_t i = 0; i < prev_centroids_.size(); ++i) {
      if (prev_used[i]) continue;
      for (size_t j = 0; j < centroids.size(); ++j) {
        if (cur_used[j]) continue;
        const float d = (prev_centroids_[i] - centroids[j]).norm();
        if (d < best) best = d, bp = i, bc = j;
      }
    }
    if (best > gate) break;
    clusters[bc].id = prev_ids_[bp];
    clusters[bc].track_length = prev_lengths_[bp] + 1;
    reused.insert(prev_ids_[bp]);
    prev_used[bp] = cur_used[bc] = true;
  }
  int next = 0;
  prev_ids_.clear();
  prev_lengths_.clear();
  for (auto& cl : clusters) {
    if (cl.id == -1) {
      while (reused.count(next)) ++next;
      cl.id = next++;
    }
    prev_ids_.push_back(cl.id);
    prev_lengths_.push_back(cl.track_length);
  }
  prev_centroids_ = std::move(centroids);
}

std::vector<Track> Dynablox::process(const Frame& f) {
  dynamic_.clear();
  if (std::string why = frame_problem(f, last_stamp_); !why.empty()) {
    ++warnings_.rejected_frames;
    warnings_.last = std::move(why);
    return {};
  }
  last_stamp_ = f.stamp;
  const auto t0 = Clock::now();
  const int t = ++frame_;
  // 1. The scan in the world frame, with the pose at the stamp; non-finite points are left out.
  const Eigen::Isometry3f T_G_C = f.T_world_sensor.cast<float>();
  points_C_.clear();
  cloud_.clear();
  for (const auto& p : f.points) {
    const Eigen::Vector3f q(p.x, p.y, p.z);
    if (!q.allFinite()) {
      ++warnings_.dropped_points;
      continue;
    }
    points_C_.push_back(q);
    cloud_.push_back(T_G_C * q);
  }
  // 2. The point map, on the blocks that exist; occupied voxels take this frame, ever-free ones seed.
  PointMap map;
  std::vector<std::pair<int64_t, uint32_t>> keyed;
  std::vector<Eigen::Vector3i> globals;
  keyed.reserve(cloud_.size());
  for (uint32_t i = 0; i < cloud_.size(); ++i) {
    Eigen::Vector3i g;
    if (!layer_.block(layer_.block_index(cloud_[i])) || !layer_.global_voxel_index(cloud_[i], g)) continue;
    keyed.emplace_back(PointMap::key(g), i);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Eigen::Vector3i> seeds;
  map.order.reserve(keyed.size());
  for (size_t a = 0; a < keyed.size();) {
    size_t b = a;
    while (b < keyed.size() && keyed[b].first == keyed[a].first) map.order.push_back(keyed[b++].second);
    Eigen::Vector3i g;
    layer_.global_voxel_index(cloud_[keyed[a].second], g);
    map.voxels.emplace(keyed[a].first, std::make_pair(static_cast<uint32_t>(a), static_cast<uint32_t>(b)));
    TsdfVoxel* v = layer_.voxel(g);
    v->last_lidar_occupied = t;
    v->clustering_processed = false;
    if (v->ever_free) seeds.push_back(g);
    a = b;
  }
  const auto t1 = Clock::now();
  // 3. Clusters from the ever-free state of the frames before.
  auto clusters = cluster_scan(layer_, map, seeds, t, cloud_, config_.clustering);
  const auto t2 = Clock::now();
  // 4. Tracking; every cluster tracked long enough is reported.
  track(clusters, cloud_);
  std::vector<Track> out;
  for (const auto& cl : clusters) {
    if (cl.track_length < config_.tracking.min_track_duration) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const uint32_t i : cl.points) c += cloud_[i].cast<double>();
    c /= static_cast<double>(cl.points.size());
    out.push_back({static_cast<uint32_t>(cl.id), c, Vec3::Zero(), cl.min.cast<double>(), cl.max.cast<double>(),
                   Source::detection_3d});
    for (const uint32_t i : cl.points) dynamic_.push_back(cloud_[i].cast<double>());
  }
  const auto t3 = Clock::now();
  // 5. and 6. The ever-free pass, then this scan into the TSDF.
  ever_free_.update(t);
  tsdf_.integrate(T_G_C, points_C_);
  const auto t4 = Clock::now();
  times_ = {ms(t0, t1), ms(t3, t4), ms(t1, t2), ms(t2, t3)};
  return out;
}

}  // namespace storm::detector::dynablox
