// Dynablox as the original does it (detector/dynablox/): exact answers from a sensor at the centre
// of a sphere, where every range is the radius and the TSDF is known in closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "detector/dynablox/dynablox.hpp"
#include "detector/dynablox/ever_free.hpp"
#include "detector/dynablox/projective_integrator.hpp"

using namespace storm::detector;
using namespace storm::detector::dynablox;

namespace {

constexpr double kRadius = 3.0;

// One return per pixel of Dynablox's Mid-360 range image (at the pixel's middle), all at the
// sphere's radius, plus `extra` points (sensor frame).
std::vector<Eigen::Vector3f> sphere_scan(const TsdfConfig& c, const std::vector<Eigen::Vector3f>& extra = {}) {
  std::vector<Eigen::Vector3f> pts;
  const double fov = c.vertical_fov * M_PI / 180.0;
  for (int h = 0; h < c.vertical_resolution - 1; ++h)
    for (int w = 1; w < c.horizontal_resolution - 1; ++w) {
      const double alt = fov * (0.5 - (h + 0.5) / (c.vertical_resolution - 1.0));
      const double az = 2 * M_PI * (w + 0.5) / c.horizontal_resolution;
      pts.emplace_back(Eigen::Vector3d(std::cos(alt) * std::cos(az), -std::cos(alt) * std::sin(az), std::sin(alt))
                           .cast<float>() *
                       static_cast<float>(kRadius));
    }
  pts.insert(pts.end(), extra.begin(), extra.end());
  return pts;
}

Frame frame_of(const std::vector<Eigen::Vector3f>& pts, int k) {
  Frame f;
  f.t_start = 0.1 * k;
  f.stamp = 0.1 * k + 0.099;
  for (const auto& p : pts) f.points.push_back({p.x(), p.y(), p.z(), 100.f, 0.f});
  return f;
}

// n points on a 3 cm lattice from `at`, 5 x 5 per layer (sensor = world frame here).
std::vector<Eigen::Vector3f> blob(const Eigen::Vector3f& at, int n) {
  std::vector<Eigen::Vector3f> out;
  for (int i = 0; i < n; ++i)
    out.push_back(at + Eigen::Vector3f(0.03f * static_cast<float>(i % 5), 0.03f * static_cast<float>((i / 5) % 5),
                                       0.03f * static_cast<float>(i / 25)));
  return out;
}

}  // namespace

TEST_CASE("dynablox TSDF: from the centre of a sphere, every observed voxel holds min(trunc, R - d)",
          "[dynablox][tsdf]") {
  const TsdfConfig c;
  TsdfLayer layer(static_cast<float>(c.voxel_size), c.voxels_per_side);
  ProjectiveIntegrator tsdf(c, layer);
  const auto scan = sphere_scan(c);
  tsdf.integrate(Eigen::Isometry3f::Identity(), scan);
  // Every block a ray crosses up to 0.4 m behind its point exists, and no other: within +-52 deg
  // of elevation they are among the 4 x 4 x 2 blocks of 3.2 m around the sensor.
  for (const auto& p : scan) {
    REQUIRE(layer.block(layer.block_index(p * static_cast<float>((kRadius + 0.39) / kRadius))));
    REQUIRE(layer.block(layer.block_index(p * 0.5f)));
  }
  CHECK(layer.blocks().size() <= 32);
  const double k = c.voxel_size * c.horizontal_resolution / (2 * M_PI) * c.voxel_size * c.vertical_resolution /
                   (c.vertical_fov * M_PI / 180.0);
  size_t observed = 0, checked_free = 0;
  for (const auto& blk : layer.blocks())
    for (size_t i = 0; i < blk.voxels.size(); ++i) {
      const TsdfVoxel& v = blk.voxels[i];
      const Eigen::Vector3d p = layer.voxel_center(layer.global_index(blk, i)).cast<double>();
      const double d = p.norm();
      const double elev = std::asin(p.z() / d) * 180.0 / M_PI;
      INFO("voxel at " << p.transpose() << ", d " << d << ", elevation " << elev);
      if (v.weight > 0) {
        ++observed;
        REQUIRE(d >= 0.5);
        REQUIRE(d <= kRadius + 0.4 + 1e-6);
        REQUIRE(std::abs(elev) <= 52.0 + 1e-6);
        REQUIRE(v.distance == Approx(std::min(0.4, kRadius - d)).margin(1e-5));
        const double sdf = kRadius - d;
        const double w = k / (d * d) * (sdf < -0.2 ? (0.4 + sdf) / 0.2 : 1.0);
        REQUIRE(v.weight == Approx(w).epsilon(1e-3));
      } else if (d > 0.6 && d < kRadius + 0.35 && std::abs(elev) < 50.0) {
        // Unobserved inside the image: only where the azimuth falls on the first or last column.
        const double az = std::atan2(-p.y(), p.x());
        const double col = (az < 0 ? az + 2 * M_PI : az) * c.horizontal_resolution / (2 * M_PI);
        REQUIRE((col <= 1.0 + 1e-3 || col >= c.horizontal_resolution - 1.0 - 1e-3));
      }
      checked_free += v.weight > 0 && v.distance == Approx(0.4f);
    }
  CHECK(observed > 10000);
  CHECK(checked_free > 5000);
}

TEST_CASE("dynablox ever-free: free voxels whose whole neighbourhood is free become ever-free after the "
          "burn-in, not before",
          "[dynablox][ever-free]") {
  const Config c;
  TsdfLayer layer(static_cast<float>(c.tsdf.voxel_size), c.tsdf.voxels_per_side);
  ProjectiveIntegrator tsdf(c.tsdf, layer);
  EverFreeIntegrator ever_free(c.ever_free, layer);
  const auto scan = sphere_scan(c.tsdf);
  const auto count_free = [&] {
    size_t n = 0;
    for (const auto& blk : layer.blocks())
      for (const auto& v : blk.voxels) n += v.ever_free;
    return n;
  };
  for (int t = 1; t <= 7; ++t) {
    ever_free.update(t);  // the order of Dynablox's frame: the pass, then the scan into the TSDF
    INFO("frame " << t);
    if (t < c.ever_free.burn_in_period) REQUIRE(count_free() == 0);
    tsdf.integrate(Eigen::Isometry3f::Identity(), scan);
  }
  // Free: observed and at least the occupancy threshold from the surface (or an unobserved voxel,
  // whose distance is 0, counts as occupied; a missing block as unobserved).
  const auto free = [&](const Eigen::Vector3i& g) {
    const TsdfVoxel* v = layer.voxel(g);
    return v && v->weight > 1e-6f && v->distance >= 0.3f;
  };
  size_t expected = 0;
  for (const auto& blk : layer.blocks())
    for (size_t i = 0; i < blk.voxels.size(); ++i) {
      const Eigen::Vector3i g = layer.global_index(blk, i);
      bool want = free(g);
      for (const auto& n : neighbourhood(26)) want = want && free(g + n);
      INFO("voxel " << g.transpose());
      REQUIRE(blk.voxels[i].ever_free == want);
      expected += want;
    }
  CHECK(expected > 3000);
}

TEST_CASE("dynablox: points that appear in ever-free space are a detection at their mean, one that stays "
          "is dynamic for counter_to_reset frames, then static",
          "[dynablox]") {
  const Config c;
  Dynablox det(c);
  const Eigen::Vector3f at(1.5f, 0.4f, 0.1f);
  const auto empty = sphere_scan(c.tsdf);
  const auto with = sphere_scan(c.tsdf, blob(at, 25));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : blob(at, 25)) mean += p.cast<double>() / 25.0;
  int first = -1, last = -1, count = 0;
  for (int k = 0; k < 180; ++k) {
    const auto tracks = det.process(frame_of(k >= 10 ? with : empty, k));
    if (tracks.empty()) continue;
    REQUIRE(tracks.size() == 1);
    if (first < 0) {
      first = k;
      CHECK((tracks[0].position - mean).norm() < 1e-5);
      CHECK(tracks[0].velocity.isZero());  // Dynablox estimates none
      // The box spans the voxels: whole voxels of 0.2 m around the points.
      for (int a = 0; a < 3; ++a) {
        CHECK(std::fmod(std::abs(tracks[0].box_min[a]) + 1e-6, 0.2) < 1e-5);
        CHECK(tracks[0].box_min[a] <= mean[a]);
        CHECK(tracks[0].box_max[a] >= mean[a]);
      }
    }
    CHECK(tracks[0].id == 0);  // one track all along
    last = k;
    ++count;
  }
  CHECK(first == 10);  // the first frame it is there
  // Occupied in frames 10, 11, ...: ever-free is taken back in the pass of the 150th (frame 159),
  // after that frame's clustering.
  CHECK(last == 10 + c.ever_free.counter_to_reset - 1);
  CHECK(count == c.ever_free.counter_to_reset);
}

TEST_CASE("dynablox: clusters of fewer than min_cluster_size points are not reported", "[dynablox]") {
  for (const int n : {19, 20}) {
    Dynablox det;
    const auto scan = sphere_scan(TsdfConfig{});
    size_t found = 0;
    for (int k = 0; k < 12; ++k)
      found += det.process(frame_of(k >= 10 ? sphere_scan(TsdfConfig{}, blob({1.5f, -0.6f, 0.3f}, n)) : scan, k))
                   .size();
    INFO(n << " points");
    CHECK(found == (n >= 20 ? 2u : 0u));
  }
}
