// The shipped GridNet on a rendered scene, alone and inside the full storm detector.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "detector/detector.hpp"
#include "harness/frame_from_scan.hpp"
#include "models/bev.hpp"
#include "models/gridnet.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "gridnet_helpers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

const std::string kModel = std::string(STORM_SOURCE_DIR) + "/models/gridnet.pt";

}  // namespace

TEST_CASE("the shipped GridNet sees a person walking through a room", "[gridnet][shipped]") {
  REQUIRE(std::filesystem::exists(kModel));
  models::set_torch_threads(1);
  auto net = models::GridNet::load(kModel);
  CHECK(net.config().bev.cells == 112);
  CHECK(net.config().history == 3);
  auto built = scenarios::build_scenario(
      scenarios::load_scenario(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml"), 11);
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  size_t frames = 0, overlap = 0, dynamic_cells = 0, cells_total = 0;
  for (uint64_t k = 0; k < 60; ++k) {
    const sim::Scan scan = simulator.scan(k);
    Vector2d center;
    const auto prob = net.infer(detector::gridnet_input(harness::frame_from_scan(scan)), center);
    if (prob.empty() || k < 20) continue;
    ++frames;
    size_t on = 0;
    for (float p : prob) on += p >= 0.5f;
    dynamic_cells += on;
    cells_total += prob.size();
    for (const auto& t : scan.truth) {  // a dynamic cell within the person's footprint (grown a cell)
      bool hit = false;
      for (size_t cell = 0; cell < prob.size() && !hit; ++cell) {
        if (prob[cell] < 0.5f) continue;
        const Vector2d cc = models::cell_center(net.config().bev, center, static_cast<int64_t>(cell));
        hit = cc.x() >= t.box.min.x() - 0.2 && cc.x() <= t.box.max.x() + 0.2 &&
              cc.y() >= t.box.min.y() - 0.2 && cc.y() <= t.box.max.y() + 0.2;
      }
      overlap += hit;
    }
  }
  INFO("frames " << frames << ", with a dynamic cell on the person " << overlap << ", dynamic share "
                 << double(dynamic_cells) / double(cells_total));
  CHECK(double(overlap) >= 0.8 * double(frames));             // the person is seen
  CHECK(double(dynamic_cells) < 0.01 * double(cells_total));  // and the room is not
}

TEST_CASE("storm, the full detector, tracks a walker with the shipped model and reports GridNet's time",
          "[gridnet][shipped][storm]") {
  auto built = scenarios::build_scenario(
      scenarios::load_scenario(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml"));
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  auto storm = detector::make_detector("storm");
  REQUIRE(storm->name() == "storm");
  size_t found = 0, scored = 0;
  double grid_ms = 0;
  for (uint64_t k = 0; k < 60; ++k) {
    const sim::Scan scan = simulator.scan(k);
    const auto tracks = storm->process(harness::frame_from_scan(scan));
    grid_ms += storm->last_times().gridnet;
    if (scan.stamp < 2.0) continue;
    for (const auto& t : scan.truth) {
      ++scored;
      for (const auto& tr : tracks) found += (tr.position - t.center).norm() <= 0.5;
    }
  }
  CHECK(double(found) >= 0.85 * double(scored));
  CHECK(grid_ms > 0);  // GridNet ran, in its thread, every frame
}

// storm evaluate --peaks --frames: the peak table's bins partition storm-ng's misses, and the
// per-mover CSV is the same count, scan by scan (a quadcopter among obstacles: storm-ng, keeping
// clusters of 20 points, misses it often).
TEST_CASE("storm evaluate --peaks and --frames account for every missed mover", "[gridnet][shipped][cli]") {
  const auto dir = test::temp_dir("evaluate_peaks");
  test::write_text(dir / "recipe.yaml", "name: peaks\nseconds: 8.0\nsplits:\n  val:\n    - {scenario: " +
                                            std::string(STORM_SOURCE_DIR) +
                                            "/scenarios/ci/quad_11_short.yaml, seeds: [3]}\n");
  const std::string data = (dir / "data").string(), csv = (dir / "frames.csv").string();
  REQUIRE(test::shell(fmt::format("dataset {} --quiet --out {}", (dir / "recipe.yaml").string(), data)).first == 0);
  const auto run = test::shell(fmt::format(
      "evaluate {} --model {} --splits val --threshold 0.5 --min-cells 2 --skip 10 --peaks --frames {} --quiet", data,
      kModel, csv));
  const int rc = run.first;
  const std::string out = run.second;  // a named variable: lambdas cannot capture structured bindings in C++17
  INFO(out);
  REQUIRE(rc == 0);
  // The first table's row: split scans IoU P R blobs/s false/s far/s visible "ng miss" recovered ...
  const auto row = [&out](const std::string& head) {
    std::istringstream lines(out);
    std::string line;
    while (std::getline(lines, line)) {
      std::istringstream words(line);
      std::string first;
      words >> first;
      if (first != head) continue;
      std::vector<std::string> cells;
      for (std::string w; words >> w;) cells.push_back(w);
      return cells;
    }
    return std::vector<std::string>{};
  };
  const auto first = row("val");  // the first "val" line is the counts' row, the second the peaks'
  REQUIRE(first.size() >= 10);
  const long visible = std::stol(first[7]), missed = std::stol(first[8]);
  std::istringstream lines(out);
  std::string line;
  std::vector<long> peaks;
  for (int seen = 0; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string head;
    words >> head;
    if (head == "val" && ++seen == 2)
      for (std::string w; words >> w && peaks.size() < 7;) peaks.push_back(std::stol(w));
  }
  REQUIRE(peaks.size() == 7);  // misses, five bins, displaced
  CHECK(peaks[0] == missed);
  CHECK(peaks[1] + peaks[2] + peaks[3] + peaks[4] + peaks[5] == missed);
  CHECK(peaks[4] == 0);  // [0.5, the threshold) is empty at threshold 0.5
  CHECK(missed > 0);
  // The CSV: a row per visible mover and scan; its misses and their peaks are the tables' counts.
  std::istringstream rows(test::read_file(csv));
  REQUIRE(std::getline(rows, line));
  CHECK(line == "sequence,frame,stamp,truth_id,kind,x,y,z,speed,returns,ng_hit,peak,blob");
  long n = 0, misses = 0, over = 0;
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    REQUIRE(f.size() == 13);
    ++n;
    if (f[10] == "0") ++misses, over += std::stod(f[11]) >= 0.5;
  }
  CHECK(n == visible);
  CHECK(misses == missed);
  CHECK(over == peaks[5]);
}
