// Why three hand-written parts stay (common/README.md, "Well-kept libraries"): each timed beside
// what PCL offers for the same job, on scans of the paper's busiest room (humans_31, seed 1), one
// thread. Prints one line per comparison; the figures are quoted in the parts' comments.
//   build/tests/bench/compare_pcl [--scans 20] [--scenario scenarios/paper/humans_31.yaml]
//
// - cluster_indices (detector/clustering.hpp): STORM's voxel-connectivity clustering of the
//   dynamic points, against pcl::EuclideanClusterExtraction with a k-d tree at the distance of
//   two touching voxels' centres (0.2 m x sqrt(3)), on the points of the moving actors and on the
//   whole scan.
// - dbscan (detector/lvdot/dbscan.hpp): LV-DOT's DBSCAN on its 0.1 m downsampled cloud, against
//   pcl::EuclideanClusterExtraction at eps (which is DBSCAN with one neighbour: the cheaper job).
// - walk_voxels (detector/voxel_walk.hpp): the free-space rays of MOS, every point's ray through
//   the 0.2 m grid, against pcl::VoxelGridOcclusionEstimation::occlusionEstimation (its ray
//   traversal) on the same points.
#include <pcl/filters/voxel_grid_occlusion_estimation.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "detector/clustering.hpp"
#include "detector/lvdot/config.hpp"
#include "detector/lvdot/dbscan.hpp"
#include "detector/occupancy_grid.hpp"
#include "detector/voxel_walk.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/simulator.hpp"

using namespace storm;
using Clock = std::chrono::steady_clock;

namespace {

// Median ms of `reps` runs of `f`.
double time_ms(int reps, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_of(const std::vector<Eigen::Vector3d>& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                      static_cast<float>(p.z())));
  return c;
}

size_t pcl_euclidean(const pcl::PointCloud<pcl::PointXYZ>::Ptr& c, double tolerance) {
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(c);
  std::vector<pcl::PointIndices> out;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(static_cast<pcl::uindex_t>(c->size()));
  ec.setSearchMethod(tree);
  ec.setInputCloud(c);
  ec.extract(out);
  return out.size();
}

// One mean point per `voxel`, as LV-DOT's pre-processing makes it.
std::vector<Eigen::Vector3d> downsampled(const std::vector<Eigen::Vector3d>& pts, double voxel) {
  std::vector<std::pair<std::array<int64_t, 3>, Eigen::Vector3d>> keyed;
  for (const auto& p : pts)
    keyed.push_back({{static_cast<int64_t>(std::floor(p.x() / voxel)), static_cast<int64_t>(std::floor(p.y() / voxel)),
                      static_cast<int64_t>(std::floor(p.z() / voxel))},
                     p});
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3d> out;
  for (size_t a = 0; a < keyed.size();) {
    size_t b = a;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (; b < keyed.size() && keyed[b].first == keyed[a].first; ++b) sum += keyed[b].second;
    out.push_back(sum / static_cast<double>(b - a));
    a = b;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int scans = 20;
  std::string file = std::string(STORM_SOURCE_DIR) + "/scenarios/paper/humans_31.yaml";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--scans") == 0) scans = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--scenario") == 0) file = argv[i + 1];
  }
  auto built = scenarios::build_scenario(scenarios::load_scenario(file), 1);
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  double ours_dyn = 0, pcl_dyn = 0, ours_all = 0, pcl_all = 0, ours_db = 0, pcl_db = 0, ours_walk = 0, pcl_walk = 0;
  size_t n_dyn = 0, n_all = 0, n_db = 0, rays = 0;
  for (int k = 0; k < scans; ++k) {
    const sim::Scan s = simulator.scan(static_cast<uint64_t>(30 + k));  // after the first 3 s
    std::vector<Eigen::Vector3d> all, dyn;
    for (const auto& p : s.points) {
      const Eigen::Vector3d w = s.T_world_sensor * Eigen::Vector3d(p.x, p.y, p.z);
      all.push_back(w);
      if (p.label != 0) dyn.push_back(w);
    }
    n_dyn += dyn.size(), n_all += all.size();
    const auto c_dyn = cloud_of(dyn), c_all = cloud_of(all);
    ours_dyn += time_ms(5, [&] { detector::cluster_indices(dyn, 0.2); });
    pcl_dyn += time_ms(5, [&] { pcl_euclidean(c_dyn, 0.2 * std::sqrt(3.0)); });
    ours_all += time_ms(3, [&] { detector::cluster_indices(all, 0.2); });
    pcl_all += time_ms(3, [&] { pcl_euclidean(c_all, 0.2 * std::sqrt(3.0)); });
    // LV-DOT: its height band, 0.1 m means, its LiDAR DBSCAN (radius sqrt(0.05) m, 10 points).
    const detector::lvdot::Config lv;
    std::vector<Eigen::Vector3d> band;
    for (const auto& p : all)
      if (p.z() >= lv.ground_height && p.z() <= lv.roof_height) band.push_back(p);
    const auto pts = downsampled(band, 0.1);
    std::vector<Eigen::Vector3f> fpts;
    for (const auto& p : pts) fpts.push_back(p.cast<float>());
    n_db += pts.size();
    const auto c_db = cloud_of(pts);
    ours_db += time_ms(3, [&] { detector::lvdot::dbscan(fpts, static_cast<float>(lv.lidar_DBSCAN_epsilon), lv.lidar_DBSCAN_min_points); });
    pcl_db += time_ms(3, [&] { pcl_euclidean(c_db, std::sqrt(lv.lidar_DBSCAN_epsilon)); });
    // Free-space rays: the sensor to every point, through the 0.2 m grid of MOS.
    const Eigen::Vector3d origin = s.T_world_sensor.translation();
    const detector::OccupancyGrid grid(detector::GridConfig{}, origin);
    size_t sink = 0;
    ours_walk += time_ms(3, [&] {
      for (const auto& p : all) detector::walk_voxels(grid, origin, p, [&](size_t i) { sink += i & 1; });
    });
    pcl::VoxelGridOcclusionEstimation<pcl::PointXYZ> vg;
    c_all->sensor_origin_ = Eigen::Vector4f(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                           static_cast<float>(origin.z()), 0.f);
    vg.setInputCloud(c_all);
    vg.setLeafSize(0.2f, 0.2f, 0.2f);
    vg.initializeVoxelGrid();
    pcl_walk += time_ms(3, [&] {
      std::vector<Eigen::Vector3i, Eigen::aligned_allocator<Eigen::Vector3i>> ray;
      int state = 0;
      for (const auto& q : *c_all) vg.occlusionEstimation(state, ray, vg.getGridCoordinates(q.x, q.y, q.z));
      sink += ray.size();
    });
    rays += all.size();
    if (sink == 42) std::printf(" ");  // keeps the walks from being optimised away
  }
  const double n = scans;
  std::printf("%d scans of %s (seed 1), one thread, median of repetitions, mean over scans:\n", scans, file.c_str());
  std::printf("voxel clustering, %.0f moving-actor points: cluster_indices %.3f ms, PCL EuclideanClusterExtraction "
              "(k-d tree, %.3f m) %.3f ms (%.1fx)\n",
              static_cast<double>(n_dyn) / n, ours_dyn / n, 0.2 * std::sqrt(3.0), pcl_dyn / n, pcl_dyn / ours_dyn);
  std::printf("voxel clustering, the whole scan (%.0f points): cluster_indices %.2f ms, PCL %.2f ms (%.1fx)\n",
              static_cast<double>(n_all) / n, ours_all / n, pcl_all / n, pcl_all / ours_all);
  std::printf("LV-DOT DBSCAN, %.0f points (0.1 m means): dbscan %.2f ms, PCL EuclideanClusterExtraction (eps, one "
              "neighbour) %.2f ms (%.1fx)\n",
              static_cast<double>(n_db) / n, ours_db / n, pcl_db / n, pcl_db / ours_db);
  std::printf("free-space rays, %.0f per scan: walk_voxels %.2f ms, PCL VoxelGridOcclusionEstimation %.2f ms (%.1fx)\n",
              static_cast<double>(rays) / n, ours_walk / n, pcl_walk / n, pcl_walk / ours_walk);
  return 0;
}
