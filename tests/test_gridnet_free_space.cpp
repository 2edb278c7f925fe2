// GridNet's free-space channel (models/bev.hpp free_space_grid, BevConfig::free_space): the cells a
// scan's rays cross at body height, exact on single rays, and the network that takes them as one
// more canvas channel (model file key, batch packing, cached inference equal to a batch).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "models/bev.hpp"
#include "models/dataset.hpp"
#include "models/gridnet.hpp"
#include "models/model_file.hpp"
#include "gridnet_helpers.hpp"

using namespace storm;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// A scan from a sensor at (0.05, 0.05, z) with the given sensor-frame points.
models::ScanInput scan_at(double z, std::vector<std::array<float, 4>> points) {
  models::ScanInput s;
  s.T_world_sensor.translation() = Vector3d(0.05, 0.05, z);
  s.points = std::move(points);
  return s;
}

// The cells (row 56 of the default grid centred on the origin) with a value, by column.
std::vector<int> free_columns(const std::vector<float>& f, int row = 56) {
  std::vector<int> cols;
  for (int col = 0; col < 112; ++col)
    if (f[static_cast<size_t>(row * 112 + col)] > 0) cols.push_back(col);
  return cols;
}

std::vector<int> range(int a, int b) {
  std::vector<int> v;
  for (int i = a; i <= b; ++i) v.push_back(i);
  return v;
}

}  // namespace

TEST_CASE("bev: heights are measured from the floor (BevConfig::floor), the floor's returns left out by z_min",
          "[gridnet]") {
  // A sensor 1 m above the floor, seeing a return 2 m ahead at body height (0.4 m under the
  // sensor), one on the floor 3 m ahead and one 2.3 m above the floor: in a world whose floor is
  // at 0, and the same scan with the world's origin at the sensor (floor at -1).
  const std::vector<std::array<float, 4>> pts = {{2.f, 0.f, -0.4f, 50.f}, {3.f, 0.f, -1.f, 80.f}, {1.f, 0.f, 1.3f, 9.f}};
  models::BevConfig a;
  a.free_space = 1;
  models::BevConfig b = a;
  b.floor = -1.0;
  const auto pa = models::pillarize(a, scan_at(1.0, pts), Vector2d(0, 0));
  const auto pb = models::pillarize(b, scan_at(0.0, pts), Vector2d(0, 0));
  REQUIRE(pa.pillars == 3);
  REQUIRE(pb.pillars == 3);
  CHECK(pa.cells == pb.cells);
  for (size_t k = 0; k < pa.features.size(); ++k) CHECK(pa.features[k] == Approx(pb.features[k]).margin(1e-6));
  CHECK(pa.features[2 * 16 * 3 + 1] == Approx(0.5 * 0.6));  // feature z: 0.6 m above the floor, scaled 0.5
  CHECK(pa.free == pb.free);
  CHECK(free_columns(pa.free) == range(56, 66));  // the floor ray is at body height (>= 0.3 m) for 2.1 m
  // z_min 0.1 leaves the floor's return out and keeps the others, in both worlds.
  a.z_min = b.z_min = 0.1;
  CHECK(models::pillarize(a, scan_at(1.0, pts), Vector2d(0, 0)).pillars == 2);
  CHECK(models::pillarize(b, scan_at(0.0, pts), Vector2d(0, 0)).cells == models::pillarize(a, scan_at(1.0, pts), Vector2d(0, 0)).cells);
  const auto v = models::visible_target_grid(b, Vector2d(0, 0), Vector3d(0.05, 0.05, 0.0),
                                             {Vector3d(2.05, 0.05, -1.0), Vector3d(1.05, 0.05, -0.3)});
  size_t on = 0;
  for (auto x : v) on += x;
  CHECK(on == 1);  // the return on the floor is no target cell
}

TEST_CASE("free space: a ray at body height frees the cells from the sensor's to the one before its return",
          "[gridnet]") {
  const models::BevConfig c;  // 0.2 m cells, 112 x 112, centred on (0, 0): the sensor in cell (56, 56)
  const Vector2d center(0, 0);
  const float one = static_cast<float>(1 - std::exp(-0.5));
  // Horizontal at z = 1 m, 2 m in +x: the return in column 66, columns 56 .. 65 crossed once.
  auto f = models::free_space_grid(c, scan_at(1.0, {{2.f, 0.f, 0.f, 50.f}}), center);
  CHECK(free_columns(f) == range(56, 65));
  CHECK(f[56 * 112 + 60] == Approx(one));
  double total = 0;
  for (float x : f) total += x;
  CHECK(total == Approx(10 * one));  // nothing off the ray's row
  // Two rays through the same cells: 1 - exp(-1).
  f = models::free_space_grid(c, scan_at(1.0, {{2.f, 0.f, 0.f, 50.f}, {1.f, 0.f, 0.f, 50.f}}), center);
  CHECK(f[56 * 112 + 58] == Approx(1 - std::exp(-1.0)));
  CHECK(f[56 * 112 + 62] == Approx(one));
  // Down to the floor (z 1 -> 0 over 10 cells): mid-cell height 1 - (col + 0.5 - 56.25) / 10, so
  // columns 63 .. 65 lie below 0.3 m, a floor return's own neighbourhood, not body height.
  f = models::free_space_grid(c, scan_at(1.0, {{2.f, 0.f, -1.f, 50.f}}), center);
  CHECK(free_columns(f) == range(56, 62));
  // Above body height (z 2.5 m), nearer than min_range, or not finite: no free space.
  f = models::free_space_grid(c, scan_at(2.5, {{2.f, 0.f, 0.f, 50.f}}), center);
  CHECK(free_columns(f).empty());
  f = models::free_space_grid(c, scan_at(1.0, {{0.2f, 0.f, 0.f, 50.f}, {NAN, 0.f, 0.f, 50.f}}), center);
  CHECK(free_columns(f).empty());
  // In -y (rows 55 down to 47, column 56), through another grid centre: the cells shift with it.
  f = models::free_space_grid(c, scan_at(1.0, {{0.f, -2.f, 0.f, 50.f}}), Vector2d(0.2, 0));
  std::vector<int> rows;
  for (int row = 0; row < 112; ++row)
    if (f[static_cast<size_t>(row * 112 + 55)] > 0) rows.push_back(row);
  CHECK(rows == range(47, 56));
  // pillarize carries it only when the configuration asks.
  CHECK(models::pillarize(c, scan_at(1.0, {{2.f, 0.f, 0.f, 50.f}}), center).free.empty());
  models::BevConfig cf = c;
  cf.free_space = 1;
  CHECK(models::pillarize(cf, scan_at(1.0, {{2.f, 0.f, 0.f, 50.f}}), center).free ==
        models::free_space_grid(cf, scan_at(1.0, {{2.f, 0.f, 0.f, 50.f}}), center));
}

TEST_CASE("a free-space GridNet: its model file says so, and cached inference equals a batch", "[gridnet]") {
  models::GridNetConfig cfg = test::tiny_gridnet();
  cfg.width = 8;
  CHECK(models::config_string(cfg).find("free_space") == std::string::npos);  // the default: as before
  cfg.bev.free_space = 1;
  const std::string line = models::config_string(cfg);
  CHECK(line.find(" free_space=1") != std::string::npos);
  CHECK(models::parse_config(line, "m.pt").bev.free_space == 1);
  CHECK_THROWS_WITH(models::parse_config(line + " free_space=2", "m.pt"),
                    Catch::Contains("free_space = 2: allowed 0"));
  models::set_torch_threads(1);
  // A sensor moving 0.5 m (one cell) per scan past a wall of returns 3 m to its side.
  std::vector<models::ScanInput> scans(6);
  for (size_t k = 0; k < scans.size(); ++k) {
    scans[k].T_world_sensor.translation() = Vector3d(0.5 * static_cast<double>(k), 0, 1);
    scans[k].v_body = Vector3d(5, 0, 0);
    for (int i = -4; i <= 4; ++i) scans[k].points.push_back({0.4f * static_cast<float>(i), 3.f, 0.f, 80.f});
  }
  for (const int aligned : {1, 0}) {
    cfg.aligned = aligned;
    models::GridNet net(cfg, 5);
    Vector2d center;
    std::vector<float> cached;
    for (const auto& s : scans) cached = net.infer(s, center);
    std::vector<models::Pillars> pil;
    std::vector<Vector3d> vel;
    models::make_sample(cfg.bev, scans, 5, 3, pil, vel, aligned == 1);
    REQUIRE(pil[2].free.size() == 256);
    models::Batch b = models::make_batch(cfg.bev, {pil}, {vel});
    CHECK(b.free.size() == 3 * 256);
    const auto batch = net.predict(b);
    REQUIRE(cached.size() == batch[0].size());
    for (size_t k = 0; k < cached.size(); ++k) CHECK(cached[k] == Approx(batch[0][k]).margin(1e-5));
    // The channel matters: the same batch without free space gives other probabilities.
    models::Batch blind = b;
    std::fill(blind.free.begin(), blind.free.end(), 0.f);
    const auto other = net.predict(blind);
    double diff = 0;
    for (size_t k = 0; k < other[0].size(); ++k) diff += std::abs(other[0][k] - batch[0][k]);
    CHECK(diff > 1e-4);
    // A batch without the channel is refused by name, not read past its end.
    blind.free.clear();
    CHECK_THROWS_WITH(net.predict(blind), Catch::Contains("free-space values, the model takes 768"));
  }
}

TEST_CASE("free space counted once on the lattice: every grid it covers gets free_space_grid's values, bit for bit",
          "[gridnet]") {
  // What the inference cache relies on when it re-encodes a kept scan in a moved grid.
  const models::BevConfig c;
  models::ScanInput s;
  s.T_world_sensor.translation() = Vector3d(3.13, -1.07, 0.9);
  s.T_world_sensor.linear() = Eigen::AngleAxisd(0.7, Vector3d::UnitZ()).toRotationMatrix();
  for (int k = 0; k < 2000; ++k) {  // returns all around, near and far, up and down
    const double a = 0.0031 * k * k, r = 0.5 + 0.0071 * k, e = 0.4 * std::sin(0.37 * k);
    s.points.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                        static_cast<float>(r * std::sin(e)), 40.f});
  }
  const Vector2d own = models::grid_center(c, s.T_world_sensor.translation());
  const auto counts = models::free_space_counts(c, s, own, 5);
  CHECK(counts.cols == 122);
  for (const Vector2d& shift : {Vector2d(0, 0), Vector2d(1.0, 0), Vector2d(-1.0, 0.6), Vector2d(0.4, -1.0)}) {
    const Vector2d center = models::grid_center(c, Vector3d(own.x() + shift.x(), own.y() + shift.y(), 0));
    std::vector<float> windowed;
    REQUIRE(models::free_space_window(c, counts, center, windowed));
    const auto direct = models::free_space_grid(c, s, center);
    CHECK(windowed == direct);  // exact
    double total = 0;
    for (float x : direct) total += x;
    CHECK(total > 100);  // the rays free a few thousand cells: not a vacuous comparison
    models::BevConfig cf = c;
    cf.free_space = 1;
    CHECK(models::pillarize(cf, s, center, &counts).free == direct);
  }
  // Against a plain walk (every step checked, the axis chosen by a branch): the same counts, for a
  // window holding most rays whole and one cut short by the rays beyond it.
  for (const int margin : {24, 0}) {
    const auto fast = models::free_space_counts(c, s, own, margin);
    std::vector<float> ref(fast.n.size(), 0.f);
    const Vector3d o = s.T_world_sensor.translation();
    const double ou = o.x() / c.resolution, ov = o.y() / c.resolution;
    const int64_t u0 = static_cast<int64_t>(std::floor(ou)), v0 = static_cast<int64_t>(std::floor(ov));
    for (const auto& p : s.points) {
      const Vector3d ps(p[0], p[1], p[2]);
      const Vector3d w = s.T_world_sensor * ps;
      const double du = (w.x() - o.x()) / c.resolution, dv = (w.y() - o.y()) / c.resolution, dz = w.z() - o.z();
      const int su = du > 0 ? 1 : -1, sv = dv > 0 ? 1 : -1;
      const double tdu = std::abs(1.0 / du), tdv = std::abs(1.0 / dv);
      double tu = (su > 0 ? static_cast<double>(u0 + 1) - ou : ou - static_cast<double>(u0)) * tdu;
      double tv = (sv > 0 ? static_cast<double>(v0 + 1) - ov : ov - static_cast<double>(v0)) * tdv;
      int64_t cu = u0 - fast.col0, cv = v0 - fast.row0;
      const int64_t steps = std::abs(static_cast<int64_t>(std::floor(ou + du)) - u0) +
                            std::abs(static_cast<int64_t>(std::floor(ov + dv)) - v0);
      double t0 = 0;
      for (int64_t k = 0; k < steps; ++k) {
        const double t1 = std::min(tu, tv), z = o.z() - c.floor + 0.5 * (t0 + t1) * dz;
        if (z >= models::kFreeZLow && z <= models::kFreeZHigh && cu >= 0 && cv >= 0 && cu < fast.cols &&
            cv < fast.rows)
          ref[static_cast<size_t>(cv * fast.cols + cu)] += 1.f;
        if (tu < tv) cu += su, tu += tdu;
        else cv += sv, tv += tdv;
        t0 = t1;
      }
    }
    CHECK(fast.n == ref);
  }
  // Six cells away the margin of five does not cover the grid: refused, and pillarize walks anew.
  const Vector2d far = models::grid_center(c, Vector3d(own.x() + 1.2, own.y(), 0));
  std::vector<float> out{1.f};
  CHECK_FALSE(models::free_space_window(c, counts, far, out));
  CHECK(out == std::vector<float>{1.f});
  models::BevConfig cf = c;
  cf.free_space = 1;
  CHECK(models::pillarize(cf, s, far, &counts).free == models::free_space_grid(c, s, far));
}

TEST_CASE("GridNet::prepare re-encodes the history for the next grid between scans and changes no output",
          "[gridnet]") {
  models::GridNetConfig cfg = test::tiny_gridnet();
  cfg.width = 8;
  cfg.bev.free_space = 1;
  cfg.stride = 2;
  models::set_torch_threads(1);
  // A sensor crossing a cell (0.5 m) every other scan, then resting: a wall of returns to its side.
  std::vector<models::ScanInput> scans(14);
  for (size_t k = 0; k < scans.size(); ++k) {
    const double x = 0.26 * static_cast<double>(std::min<size_t>(k, 9));
    scans[k].T_world_sensor.translation() = Vector3d(x, 0, 1);
    scans[k].v_body = Vector3d(k < 9 ? 2.6 : 0, 0, 0);
    for (int i = -4; i <= 4; ++i)
      scans[k].points.push_back({0.4f * static_cast<float>(i) - static_cast<float>(x), 3.f, 0.f, 80.f});
  }
  models::GridNet plain(cfg, 7), prepared(cfg, 7);
  int moving = 0, resting = 0;
  for (size_t k = 0; k < scans.size(); ++k) {
    Vector2d c1, c2;
    const auto a = plain.infer(scans[k], c1);
    const auto b = prepared.infer(scans[k], c2);
    CHECK(c1 == c2);
    CHECK(a == b);  // bit for bit: the same encodings and LSTM steps, computed earlier
    if (!a.empty()) CHECK(plain.last_recurred());  // without prepare each answer runs the older scans' steps
    if (k >= 11) CHECK_FALSE(prepared.last_recurred());  // at rest prepare foresaw the grid: one step left
    const int e = prepared.prepare();
    if (k < 8) moving += e;
    if (k >= 11) resting += e;
  }
  CHECK(moving > 0);   // the grid moves: the history is re-encoded ahead
  CHECK(resting == 0);  // at rest everything is already in its grid
}
