// Output formats, crash-safe writing and the simulate verb end to end.
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "sim/builtin_scenes.hpp"
#include "common/atomic_file.hpp"
#include "sim/writers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
namespace fs = std::filesystem;

namespace {
sim::Scan demo_scan() {
  static auto scene = sim::make_demo_scene(1.0);
  sim::Simulator simulator(scene.world, scene.rig, sim::SimulatorConfig{});
  return simulator.scan(2);
}
int run(std::vector<std::string> args) {
  args.insert(args.begin(), "storm");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cli::run_cli(static_cast<int>(argv.size()), argv.data());
}
}  // namespace

TEST_CASE("PCD: binary v0.7 with x y z intensity t label, readable back", "[writers]") {
  const sim::Scan scan = demo_scan();
  const std::string pcd = sim::encode_pcd(scan);
  const std::string header_end = "DATA binary\n";
  const size_t body = pcd.find(header_end) + header_end.size();
  CHECK(pcd.find("FIELDS x y z intensity t label\n") != std::string::npos);
  CHECK(pcd.find("TYPE F F F F F U\n") != std::string::npos);
  CHECK(pcd.find(fmt::format("POINTS {}\n", scan.points.size())) != std::string::npos);
  REQUIRE(pcd.size() - body == scan.points.size() * 24);
  for (size_t i : {size_t(0), scan.points.size() / 2, scan.points.size() - 1}) {
    float xyzit[5];
    uint32_t label;
    std::memcpy(xyzit, pcd.data() + body + 24 * i, 20);
    std::memcpy(&label, pcd.data() + body + 24 * i + 20, 4);
    CHECK(xyzit[0] == scan.points[i].x);
    CHECK(xyzit[4] == scan.points[i].t);
    CHECK(label == scan.points[i].label);
  }
}

TEST_CASE("SemanticKITTI: bin is float32 x y z intensity, labels semantic | instance << 16", "[writers]") {
  const sim::Scan scan = demo_scan();
  const std::string bin = sim::encode_kitti_bin(scan), lab = sim::encode_kitti_label(scan);
  REQUIRE(bin.size() == scan.points.size() * 16);
  REQUIRE(lab.size() == scan.points.size() * 4);
  size_t moving = 0;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    uint32_t l;
    std::memcpy(&l, lab.data() + 4 * i, 4);
    const uint32_t semantic = l & 0xFFFF, instance = l >> 16;
    CHECK((semantic == 9 || semantic == 251));
    CHECK((semantic == 251) == (scan.points[i].label != 0));
    CHECK(instance == scan.points[i].label);
    moving += semantic == 251;
    float v[4];
    std::memcpy(v, bin.data() + 16 * i, 16);
    REQUIRE(v[3] >= 0.f);
    REQUIRE(v[3] <= 1.f);
  }
  CHECK(moving == scan.truth.at(0).returns);
  CHECK(moving > 20);
  CHECK(
      sim::kitti_pose_line(sim::make_pose(sim::Vec3(1, 2, 3))).rfind("1.000000000e+00 0.000000000e+00", 0) ==
      0);
}

TEST_CASE("atomic writes: a failed write leaves the old file, and no temporary behind", "[writers][errors]") {
  const fs::path dir = test::temp_dir("atomic");
  common::write_file_atomic(dir / "a.txt", "first");
  CHECK(test::read_file(dir / "a.txt") == "first");
  common::write_file_atomic(dir / "a.txt", "second");
  CHECK(test::read_file(dir / "a.txt") == "second");
  CHECK_THROWS_WITH(common::write_file_atomic(dir / "missing" / "b.txt", "x"), Catch::Contains("missing/b.txt"));
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 1);
  fs::remove_all(dir);
}

TEST_CASE("storm simulate --demo --seconds 5 writes 50 scans and a complete sequence", "[writers][cli]") {
  const fs::path dir = test::temp_dir("simulate");
  REQUIRE(run({"simulate", "--demo", "--seconds", "5", "--out", dir.string(), "--quiet"}) == 0);
  size_t bins = 0;
  for (const auto& e : fs::directory_iterator(dir / "velodyne")) {
    ++bins;
    const auto label = dir / "labels" / e.path().filename().replace_extension(".label");
    REQUIRE(fs::exists(label));
    CHECK(fs::file_size(e.path()) == 4 * fs::file_size(label));
  }
  CHECK(bins == 50);
  for (const char* f : {"poses.txt", "times.txt"}) {
    std::ifstream in(dir / f);
    size_t lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
    CHECK(lines == 50);
  }
  CHECK(fs::exists(dir / "calib.txt"));
  CHECK(fs::exists(dir / "odometry.csv"));
  CHECK(test::read_file(dir / "truth.csv").find("\n49,4.999995,1,mover,box,") != std::string::npos);

  // PCD format, and byte-identical files for the same seed.
  const fs::path p1 = test::temp_dir("pcd1"), p2 = test::temp_dir("pcd2");
  REQUIRE(run({"simulate", "--demo", "--seconds", "0.3", "--format", "pcd", "--out", p1.string(),
               "--quiet"}) == 0);
  REQUIRE(run({"simulate", "--demo", "--seconds", "0.3", "--format", "pcd", "--out", p2.string(),
               "--quiet"}) == 0);
  for (const char* f : {"000000.pcd", "000002.pcd", "truth.csv", "poses.txt"})
    CHECK(test::read_file(p1 / f) == test::read_file(p2 / f));
  CHECK_FALSE(fs::exists(p1 / "000003.pcd"));
  // A shorter run into the same folder leaves no scans of the longer one behind.
  REQUIRE(run({"simulate", "--demo", "--seconds", "0.1", "--format", "pcd", "--out", p1.string(),
               "--quiet"}) == 0);
  CHECK(fs::exists(p1 / "000000.pcd"));
  CHECK_FALSE(fs::exists(p1 / "000001.pcd"));
  for (const auto& d : {dir, p1, p2}) fs::remove_all(d);
}

TEST_CASE("bad CLI input: clear error, non-zero exit, nothing that looks complete", "[cli][errors]") {
  CHECK(run({"simulate", "--demo", "--seconds", "-1", "--out", "/tmp/x"}) == 2);
  CHECK(run({"simulate", "--demo", "--format", "ply", "--out", "/tmp/x"}) == 2);
  CHECK(run({"simulate", "--demo", "--bogus-flag", "--out", "/tmp/x"}) == 2);
  CHECK(run({"simulate", "--demo"}) == 2);  // no --out
  CHECK(run({"bench", "nothing"}) == 2);
  // An output path that cannot be a folder.
  const fs::path dir = test::temp_dir("unwritable");
  common::write_file_atomic(dir / "file", "x");
  CHECK(run({"simulate", "--demo", "--seconds", "0.2", "--out", (dir / "file" / "sub").string()}) == 2);
  fs::remove_all(dir);
}
