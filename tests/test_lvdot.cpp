// The original LV-DOT's stages (detector/lvdot/) on cases whose answer follows from its code:
// the thinning's generator is glibc's rand(); DBSCAN gives the labels of the original's quadratic
// scan (written out here as the oracle); the IoU and the timers' tick count; and the whole
// pipeline on a synthetic scan of boxes moving at a known speed, where the rules decide exactly
// what is reported: nothing that stands still (its points do not move), nothing shorter than
// 0.5 m or wider than 1.3 m (the output gate), a person-sized box after the consistency check,
// and a box that stops stays dynamic (force dynamic latches).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>

#include "detector/detector.hpp"
#include "detector/lvdot/dbscan.hpp"
#include "detector/lvdot/fusion.hpp"
#include "detector/lvdot/lvdot.hpp"
#include "detector/lvdot/preprocess.hpp"
#include "detector/lvdot/rand.hpp"
#include "harness/detector_config.hpp"

using namespace storm;
using namespace storm::detector::lvdot;
using Eigen::Vector3d;
using Eigen::Vector3f;

#ifdef __GLIBC__
TEST_CASE("lvdot: the thinning's generator gives glibc's rand() sequence", "[lvdot]") {
  for (const unsigned seed : {1U, 2U, 42U, 4000000000U}) {
    std::srand(seed);
    GlibcRand g(seed);
    bool same = true;
    for (int i = 0; i < 100000 && same; ++i) same = std::rand() == g.next();
    CHECK(same);
  }
}
#endif

namespace {

// The original's DBSCAN (dbscan.cpp), written out as it scans: the oracle for the indexed one.
std::vector<int> oracle_dbscan(const std::vector<Vector3f>& pts, float eps, unsigned min_points) {
  std::vector<int> label(pts.size(), -1);
  const auto near = [&](const Vector3f& p) {
    std::vector<int> out;
    for (size_t i = 0; i < pts.size(); ++i) {
      const float dx = p.x() - pts[i].x(), dy = p.y() - pts[i].y(), dz = p.z() - pts[i].z();
      if (std::pow(dx, 2) + std::pow(dy, 2) + std::pow(dz, 2) <= eps) out.push_back(static_cast<int>(i));
    }
    return out;
  };
  int id = 1;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (label[i] != -1) continue;
    std::vector<int> seeds = near(pts[i]);
    if (seeds.size() < min_points) continue;
    size_t core = 0;
    for (size_t s = 0; s < seeds.size(); ++s) {
      label[static_cast<size_t>(seeds[s])] = id;
      if (pts[static_cast<size_t>(seeds[s])] == pts[i]) core = s;
    }
    seeds.erase(seeds.begin() + static_cast<std::ptrdiff_t>(core));
    for (size_t s = 0; s < seeds.size(); ++s) {
      const auto nb = near(pts[static_cast<size_t>(seeds[s])]);
      if (nb.size() < min_points) continue;
      for (const int k : nb)
        if (label[static_cast<size_t>(k)] == -1) {
          seeds.push_back(k);
          label[static_cast<size_t>(k)] = id;
        }
    }
    ++id;
  }
  return label;
}

}  // namespace

TEST_CASE("lvdot DBSCAN: the original's labels, its border-point rule, squared eps", "[lvdot]") {
  // Random blobs, noise and duplicated points: the indexed labels are the quadratic scan's.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3, 3);
  std::normal_distribution<float> n(0, 0.15F);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector3f> pts;
    for (int b = 0; b < 6; ++b) {
      const Vector3f c(u(rng), u(rng), 1 + 0.2F * u(rng));
      for (int k = 0; k < 60; ++k) pts.push_back(c + Vector3f(n(rng), n(rng), n(rng)));
    }
    for (int k = 0; k < 100; ++k) pts.emplace_back(u(rng), u(rng), 1 + 0.3F * u(rng));
    for (int k = 0; k < 20; ++k) pts.push_back(pts[static_cast<size_t>(k * 7)]);  // duplicates
    for (const unsigned m : {3U, 10U}) CHECK(dbscan(pts, 0.05F, static_cast<int>(m)) == oracle_dbscan(pts, 0.05F, m));
  }
  // eps is a squared distance: 0.05 m^2 reaches 0.2236 m, not 0.05 m.
  const std::vector<Vector3f> pair = {{0, 0, 0}, {0.22F, 0, 0}, {0.44F, 0, 0}};
  CHECK(dbscan(pair, 0.05F, 2) == std::vector<int>{1, 1, 1});
  CHECK(dbscan(pair, 0.04F, 2) == std::vector<int>{-1, -1, -1});  // 0.2 m: no neighbour
  // A border point between two clusters goes to the later one when it lies in the later
  // cluster's first core point's neighbourhood (the original takes every such neighbour).
  std::vector<Vector3f> two;
  for (int k = 0; k < 5; ++k) two.emplace_back(0.05F * static_cast<float>(k), 0, 0);  // A: 0 .. 0.2
  two.emplace_back(0.42F, 0, 0);  // 0.22 m from both: 3 neighbours, no core point
  for (int k = 0; k < 5; ++k) two.emplace_back(0.64F + 0.05F * static_cast<float>(k), 0, 0);  // B: 0.64 .. 0.84
  const auto l = dbscan(two, 0.05F, 4);
  CHECK(l == std::vector<int>{1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2});
  CHECK(l == oracle_dbscan(two, 0.05F, 4));
}

TEST_CASE("lvdot box IoU: the original's formulas", "[lvdot]") {
  Box a;
  a.x = 0, a.y = 0, a.z = 1, a.x_width = 1, a.y_width = 1, a.z_width = 1;
  Box b = a;
  CHECK(box_iou(a, b) == Approx(1.0));
  b.x = 0.5;  // half overlapping: 0.5 / (1 + 1 - 0.5)
  CHECK(box_iou(a, b) == Approx(1.0 / 3.0));
  b.x = 1.0;  // touching: no overlap
  CHECK(box_iou(a, b) == 0.0);
  Box small = a;  // inside: the smaller's volume over the larger's
  small.x_width = small.y_width = small.z_width = 0.5;
  CHECK(box_iou(a, small) == Approx(0.125));
  // ignore_zmin: both bottoms raised to the higher one, so a tall box and a short one on top of
  // its bottom half compare only above z = 1.
  Box tall = a, top = a;
  tall.z = 1.0, tall.z_width = 2.0;  // z 0 .. 2
  top.z = 1.5, top.z_width = 1.0;    // z 1 .. 2
  CHECK(box_iou(tall, top) == Approx(0.5));
  CHECK(box_iou(tall, top, true) == Approx(1.0));
}

TEST_CASE("lvdot preprocessing: crop, one draw per point in the crop, the previous pose, the voxel grid", "[lvdot]") {
  Config c;
  SensorPose pose;
  pose.position = Vector3d(1, 2, 0.5);
  // Points out of the +-10 m crop take no draw; points in it take one each, kept with
  // exp(-d^2 / 72): at d = 0 always (a draw of exactly RAND_MAX aside), at d = 9 m about a third.
  std::vector<Vector3f> scan = {{10.5F, 0, 0}, {0, -10.01F, 0}, {0.01F, 0, 0.5F}, {0.01F, 0, -0.45F}};
  for (int k = 0; k < 3000; ++k) scan.emplace_back(9.0F, 0, 0.5F);
  GlibcRand rng(1), mirror(1);
  const auto cloud = preprocess_cloud(scan, pose, c, rng);
  size_t kept_far = 0;
  for (size_t i = 0; i < 3002; ++i) {
    const double r = static_cast<double>(static_cast<float>(mirror.next()) / static_cast<float>(GlibcRand::kMax));
    if (i >= 2 && r < std::exp(-81.0 / 72.0)) ++kept_far;
  }
  CHECK(rng.next() == mirror.next());  // the same number of draws: 3002
  // The near point is kept and moved by the pose; the one under the floor (z = 0.05) is cut.
  REQUIRE(!cloud.empty());
  CHECK((cloud.front() - Vector3f(1.01F, 2, 1.0F)).norm() < 1e-6);
  CHECK(cloud.size() == 1 + kept_far);
  CHECK(kept_far > 900);
  CHECK(kept_far < 1100);
  // Above downsample_threshold the voxel grid runs, its first leaf already 0.11 m: the 2,000
  // copies of one point become one.
  c.downsample_threshold = 1000;
  std::vector<Vector3f> dense(2000, Vector3f(0.01F, 0, 1.0F));
  GlibcRand rng2(1);
  CHECK(preprocess_cloud(dense, pose, c, rng2).size() == 1);
}

namespace {

// A synthetic scan: the sensor at rest at (0, 0, 0.5); each object a plate of points on a 4 cm
// grid through its centre, across its motion (across x when it stands), so that every point's
// nearest point five ticks back is itself moved by the motion: the vote sees the true speed, and
// the cluster's centroid is the centre.
struct MovingBox {
  Vector3d start, velocity, size;
  double stop = 1e9;  // s after which it stands still
  [[nodiscard]] Vector3d at(double t) const { return start + velocity * std::min(t, stop); }
};

detector::Frame frame_at(int k, const std::vector<MovingBox>& boxes) {
  detector::Frame f;
  f.stamp = 0.1 * k;
  f.t_start = f.stamp - 0.1;
  f.T_world_sensor = Eigen::Translation3d(0, 0, 0.5) * Eigen::Isometry3d::Identity();
  for (const auto& b : boxes) {
    const Vector3d c = b.at(f.stamp), h = b.size / 2;
    const bool along_y = std::abs(b.velocity.y()) > std::abs(b.velocity.x());
    for (double z = -h.z(); z <= h.z() + 1e-9; z += 0.04)
      for (double s = -1; s <= 1 + 1e-9; s += 0.04 / (along_y ? h.x() : h.y())) {
        const Vector3d p = along_y ? Vector3d(c.x() + s * h.x(), c.y(), c.z() + z - 0.5)
                                   : Vector3d(c.x(), c.y() + s * h.y(), c.z() + z - 0.5);  // sensor frame
        f.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 100, 0.05F});
      }
  }
  return f;
}

// The first scan at which the detector reports a box near `b`, and the reports after it.
struct Reports {
  int first = -1;
  int after = 0, missed_after = 0;
  double worst_err = 0, worst_speed_err = 0;
};
Reports run(Lvdot& lv, const std::vector<MovingBox>& boxes, size_t which, int scans) {
  Reports r;
  for (int k = 1; k <= scans; ++k) {
    const detector::Frame f = frame_at(k, boxes);
    const auto tracks = lv.process(f);
    const detector::Track* hit = nullptr;
    for (const auto& t : tracks)
      if ((t.position - boxes[which].at(f.stamp)).head<2>().norm() < 0.3) hit = &t;
    if (hit && r.first < 0) r.first = k;
    if (r.first < 0) continue;
    ++r.after;
    if (!hit) {
      ++r.missed_after;
      continue;
    }
    r.worst_err = std::max(r.worst_err, (hit->position - boxes[which].at(f.stamp)).head<2>().norm());
    const Vector3d v = f.stamp < boxes[which].stop ? boxes[which].velocity : Vector3d::Zero();
    if (f.stamp < boxes[which].stop - 1.0) r.worst_speed_err = std::max(r.worst_speed_err, (hit->velocity - v).norm());
  }
  return r;
}

Config keep_every_point() {
  Config c;
  c.gaussian_downsample_rate = 1000;  // exp(-d^2 / 2e6): every point within 10 m is kept
  c.downsample_threshold = 1000000;
  return c;
}

}  // namespace

TEST_CASE("lvdot timers: 3 ticks per 10 Hz scan, 4 once in 33 (1,818 per 600 scans)", "[lvdot]") {
  Lvdot lv;
  for (int k = 1; k <= 600; ++k) lv.process(frame_at(k, {}));
  CHECK(lv.ticks() == 1818);
  Config c;
  c.ticks = 1;
  Lvdot once(c);
  for (int k = 1; k <= 10; ++k) once.process(frame_at(k, {}));
  CHECK(once.ticks() == 10);
}

TEST_CASE("lvdot: a person-sized box moving at 1 m/s is reported, standing, short or wide boxes never are",
          "[lvdot]") {
  const MovingBox person{{-2, 1.5, 0.9}, {1, 0, 0}, {0.5, 0.5, 1.4}};
  const MovingBox still{{2, -2, 0.9}, {0, 0, 0}, {0.5, 0.5, 1.4}};
  const MovingBox drone{{-2, -1.5, 1.2}, {0, 1, 0}, {0.4, 0.4, 0.2}};  // 0.2 m tall: |0.2 - 1.5| >= 1.0
  const MovingBox wide{{3, -3.5, 0.9}, {-1, 0, 0}, {0.6, 1.5, 1.4}};   // |1.5 - 0.5| >= 0.8
  const std::vector<MovingBox> boxes{person, still, drone, wide};
  Lvdot lv(keep_every_point(), Use{false, false});
  Reports r = run(lv, boxes, 0, 40);
  // Dynamic after 15 candidate ticks in a row (5 scans), once the cluster 5 ticks back has moved.
  CHECK(r.first >= 6);
  CHECK(r.first <= 9);
  CHECK(r.missed_after == 0);
  CHECK(r.worst_err < 0.05);        // the filter on the centroid, to a few cm
  CHECK(r.worst_speed_err < 0.35);  // m/s
  // The others: never, over the same 4 s (their own runs, so each is checked by itself).
  for (size_t i = 1; i < boxes.size(); ++i) {
    Lvdot other(keep_every_point(), Use{false, false});
    INFO("box " << i);
    CHECK(run(other, boxes, i, 40).first == -1);
  }
}

TEST_CASE("lvdot: force dynamic latches a track that stops", "[lvdot]") {
  // Moving for 3 s (30 scans, 90 entries, far more than 10 dynamic of the last 30), then still.
  const MovingBox walker{{-2, 0, 0.9}, {1, 0, 0}, {0.5, 0.5, 1.4}, 3.0};
  Lvdot lv(keep_every_point(), Use{false, false});
  const Reports r = run(lv, {walker}, 0, 60);
  REQUIRE(r.first > 0);
  CHECK(r.missed_after == 0);  // still reported for the 3 s it stands
}

TEST_CASE("lvdot on bad input: NaN points counted and left out, a stamp going back rejected", "[lvdot]") {
  Lvdot lv;
  detector::Frame f = frame_at(1, {{{1, 1, 0.9}, {0, 0, 0}, {0.5, 0.5, 1.4}}});
  f.points.push_back({std::nanf(""), 0, 0, 0, 0});
  lv.process(f);
  CHECK(lv.warnings().dropped_points == 1);
  detector::Frame back = frame_at(0, {});
  CHECK(lv.process(back).empty());
  CHECK(lv.warnings().rejected_frames == 1);
  CHECK_THROWS_WITH(([] {
                      Config c;
                      c.frame_skip = 0;
                      Lvdot bad(c);
                    }()),
                    Catch::Contains("lvdot.frame_skip = 0"));
}

TEST_CASE("lvdot: lvdot-nc, lvdot and lvdot-lidar by name, which use the camera", "[lvdot]") {
  CHECK(detector::make_detector("lvdot-nc")->name() == "lvdot-nc");
  CHECK(detector::make_detector("lvdot")->name() == "lvdot");
  CHECK(detector::make_detector("lvdot-lidar")->name() == "lvdot-lidar");
  CHECK(detector::uses_camera("lvdot-nc"));
  CHECK(detector::uses_camera("lvdot"));
  CHECK_FALSE(detector::uses_camera("lvdot-lidar"));
}

TEST_CASE("lvdot: the ROS node's rand() sequence, reseeded by its visualisation", "[lvdot]") {
  // With visualisation_reseeds_rand, the scan after a tick with LiDAR clusters is thinned with
  // glibc's sequence from srand(last cluster's id), three colour draws in: publishLidarClusters'.
  const MovingBox plate{{2, 1, 0.9}, {0, 0, 0}, {0.5, 0.5, 1.4}};
  Config c;
  c.visualisation_reseeds_rand = true;
  Lvdot lv(c, Use{false, false});
  lv.process(frame_at(1, {plate}));
  const detector::Frame second = frame_at(2, {plate});
  lv.process(second);
  std::vector<Vector3f> scan;
  for (const auto& p : second.points) scan.emplace_back(p.x, p.y, p.z);
  SensorPose pose;
  pose.position = Vector3d(0, 0, 0.5);
  GlibcRand ros(1);  // one cluster: id 1
  for (int d = 0; d < 3; ++d) (void)ros.next();
  CHECK(lv.cloud() == preprocess_cloud(scan, pose, c, ros));
  // Without it the sequence runs on from the first scan's draws.
  Lvdot plain(Config{}, Use{false, false});
  plain.process(frame_at(1, {plate}));
  plain.process(second);
  CHECK(plain.cloud() != lv.cloud());
  const auto parsed = harness::parse_detector_config("lvdot-nc:\n  lvdot: {visualisation_reseeds_rand: true}\n", "c.yaml", "lvdot-nc");
  CHECK(parsed.lvdot.visualisation_reseeds_rand);
}
