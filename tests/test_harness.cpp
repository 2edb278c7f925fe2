// The harness: jobs, results files, suites, shards, merging, replay of recordings, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/pcd.hpp"
#include "harness/results.hpp"
#include "harness/run.hpp"
#include "harness/source.hpp"
#include "harness/suite.hpp"
#include "scenarios/loader.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::harness;
using Eigen::Vector3d;

namespace {

const std::string kSrc = STORM_SOURCE_DIR;

RunResult run_scenario(const std::string& file, double seconds,
                       const std::string& detectors = "storm-ng,dynablox,lvdot-nc") {
  SourceInfo info;
  auto src = simulated_source(file, std::nullopt, seconds, info);
  return run_job(*src, info, detector_specs(detectors));
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

void check_same_counts(const RunResult& a, const RunResult& b) {
  REQUIRE(a.detectors.size() == b.detectors.size());
  CHECK(a.scored_frames == b.scored_frames);
  for (size_t d = 0; d < a.detectors.size(); ++d) {
    for (const Scoring sc : {Scoring::paper, Scoring::strict})
      for (int k = 0; k < kCurvePoints; ++k) {
        const auto& x = a.detectors[d].counts(sc)[static_cast<size_t>(k)];
        const auto& y = b.detectors[d].counts(sc)[static_cast<size_t>(k)];
        INFO(a.detectors[d].name << " at " << curve_threshold(k) << " m, " << scoring_name(sc));
        CHECK(x.tp == y.tp);
        CHECK(x.fp == y.fp);
        CHECK(x.fn == y.fn);
        CHECK(x.hits == y.hits);
        CHECK(x.err_sum == Approx(y.err_sum).margin(1e-4 * static_cast<double>(x.tp + 1)));
      }
    CHECK(a.detectors[d].fn_causes == b.detectors[d].fn_causes);
    CHECK(a.detectors[d].fp_causes == b.detectors[d].fp_causes);
  }
}

}  // namespace

TEST_CASE("truth counts within the detector's range and the Mid-360's vertical field of view", "[harness]") {
  detector::Pose T = detector::Pose::Identity();
  T.translation() = Vector3d(0, 0, 0.5);
  const RunOptions o;
  CHECK(counts_as_truth(T, {5, 0, 0.5}, o));
  CHECK(counts_as_truth(T, {-10.9, 0, 0.5}, o));
  CHECK_FALSE(counts_as_truth(T, {11.1, 0, 0.5}, o));  // beyond the 11 m grid
  CHECK(counts_as_truth(T, {5, 0, 0}, o));             // 5.7 deg below the horizon
  CHECK_FALSE(counts_as_truth(T, {2, 0, 0}, o));       // 14 deg below: under the -7 deg edge
  CHECK(counts_as_truth(T, {1, 0, 1.7}, o));           // 50 deg up
  CHECK_FALSE(counts_as_truth(T, {1, 0, 2.0}, o));     // 56 deg up: above the 52 deg edge
}

TEST_CASE("frames.csv sums to the totals in results.json, which read back exactly", "[harness]") {
  const RunResult r = run_scenario(kSrc + "/scenarios/ci/human_04_short.yaml", 5.0);
  REQUIRE(r.scored_frames == 30);
  const auto rows = parse_csv(frames_csv(r));
  REQUIRE(rows.size() > 1);
  REQUIRE(rows[0][0] == "detector");
  REQUIRE(rows[0][3] == "truth_id");
  REQUIRE(rows[0][5] == "distance");
  REQUIRE(rows[0][16] == "strict_det_id");
  REQUIRE(rows[0][18] == "belongs");
  REQUIRE(rows[0][19] == "cause");
  REQUIRE(rows[0][20] == "ignored");
  for (const auto& d : r.detectors) {
    size_t causes = 0;
    for (size_t t = 0; t < 3; ++t) {
      size_t tp = 0, strict_tp = 0, truth = 0, dets = 0, false_pos = 0, ignored = 0;
      for (size_t i = 1; i < rows.size(); ++i) {
        if (rows[i][0] != d.name) continue;
        const bool has_truth = !rows[i][3].empty(), has_det = !rows[i][4].empty();
        truth += has_truth;
        dets += has_det;  // a truth row's match, or a detection row
        tp += has_truth && has_det && std::stod(rows[i][5]) <= kTableDist[t];
        strict_tp += has_truth && !rows[i][17].empty() && std::stod(rows[i][17]) <= kTableDist[t];
        false_pos += !has_truth && rows[i][18].empty();
        ignored += rows[i][20] == "1";
        if (t == 0) causes += !rows[i][19].empty();
      }
      const Metrics m = d.at(kTableDist[t]);
      const Metrics s = d.at(kTableDist[t], Scoring::strict);
      INFO(d.name << " at " << kTableDist[t]);
      CHECK(tp == m.tp);
      CHECK(truth - tp == m.fn);
      CHECK(false_pos == m.fp);
      CHECK(dets - false_pos - ignored == m.hits);
      CHECK(ignored == m.ignored);
      CHECK(strict_tp == s.tp);
      CHECK(truth - strict_tp == s.fn);
      CHECK(dets - strict_tp - ignored == s.fp);
    }
    size_t explained = 0;
    for (const auto& [cause, n] : d.fn_causes) explained += n;
    for (const auto& [cause, n] : d.fp_causes) explained += n;
    CHECK(causes == explained);  // one cause per miss at 0.5 m and per false positive
    CHECK(explained == d.at(0.5).fn + d.at(0.5).fp);
  }
  CHECK(r.detectors[0].at(0.5).recall > 0.85);  // storm-ng finds the walker

  const auto dir = test::temp_dir("results");
  write_results(dir, r);
  const RunResult back = read_results(dir / "results.json");
  check_same_counts(r, back);
  CHECK(back.source.name == "human_04_short");
  CHECK(back.detectors[0].breakdown.at("kind").front().first == "human");
  CHECK(back.detectors[0].breakdown.at("kind").front().second.truth == 30);
  CHECK(test::read_file(dir / "frames.csv") == frames_csv(r));
}

TEST_CASE("shards cover every job exactly once, for N = 1 .. 7", "[harness][suite]") {
  for (size_t n = 1; n <= 7; ++n)
    for (size_t j = 0; j < 50; ++j) {
      int owners = 0;
      for (size_t i = 0; i < n; ++i) owners += in_shard(j, {i, n});
      CHECK(owners == 1);
    }
  const auto jobs = expand_suite(scenarios::load_suite(kSrc + "/scenarios/suites/ci.yaml"));
  REQUIRE(jobs.size() == 10);
  std::set<std::string> ids;
  for (size_t i = 0; i < jobs.size(); ++i) {
    CHECK(jobs[i].index == i);
    ids.insert(jobs[i].id);
  }
  CHECK(ids.size() == 10);
  CHECK(jobs[1].id == "box_crossing-s2");
  CHECK(parse_shard("2/3") == std::pair<size_t, size_t>{2, 3});
  for (const char* bad : {"3/2", "2/2", "0/0", "a/b", "1", "-1/2", "1/", "/2", "1/2/3"})
    CHECK_THROWS_WITH(parse_shard(bad), Catch::Contains("expected I/N with 0 <= I < N"));
}

TEST_CASE("a sharded suite merged gives the unsharded numbers, a failing criterion names itself",
          "[harness][suite]") {
  const auto dir = test::temp_dir("suite");
  const std::string file = (dir / "tiny.yaml").string();
  test::write_text(file,
                   "name: tiny\ndetectors: [storm-ng, dynablox]\nseeds: [1, 2, 3]\njobs:\n"
                   "  - scenario: " +
                       kSrc +
                       "/scenarios/ci/box_crossing.yaml\n    criteria:\n"
                       "      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.9}\n"
                       "      - {detector: dynablox, metric: f1, dist: 0.25, min: 1.5}\n");
  const auto suite = scenarios::load_suite(file);
  SuiteOptions o;
  o.seconds = 3.0;
  o.quiet = true;
  o.out = dir / "all";
  const SuiteOutcome whole = run_suite(suite, o);
  REQUIRE(whole.jobs.size() == 3);
  CHECK(whole.failed() == 3);  // f1 >= 1.5 cannot hold
  for (const auto& j : whole.jobs) {
    REQUIRE(j.criteria.size() == 2);
    CHECK(j.criteria[0].pass);
    CHECK_FALSE(j.criteria[1].pass);
    CHECK(j.criteria[1].criterion.origin.line == 8);
  }
  o.jobs = 2;
  for (size_t i = 0; i < 2; ++i) {
    o.shard = {i, 2};
    o.out = dir / ("shard" + std::to_string(i));
    CHECK(run_suite(suite, o).jobs.size() == (i == 0 ? 2u : 1u));
  }
  const SuiteOutcome merged = merge_suites({dir / "shard1", dir / "shard0"}, dir / "merged");
  REQUIRE(merged.jobs.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(merged.jobs[i].job.id == whole.jobs[i].job.id);
    const auto a = read_results(dir / "all" / "jobs" / whole.jobs[i].job.id / "results.json");
    const auto b = read_results(dir / "merged" / "jobs" / merged.jobs[i].job.id / "results.json");
    check_same_counts(a, b);
    CHECK(test::read_file(dir / "all" / "jobs" / whole.jobs[i].job.id / "frames.csv") ==
          test::read_file(dir / "merged" / "jobs" / merged.jobs[i].job.id / "frames.csv"));
    CHECK(merged.jobs[i].criteria[0].actual == whole.jobs[i].criteria[0].actual);
  }
  const std::string junit = test::read_file(dir / "merged" / "junit.xml");
  CHECK(junit.find("tests=\"6\" failures=\"3\"") != std::string::npos);
  CHECK_THROWS_WITH(merge_suites({dir / "shard0", dir / "all"}, dir / "bad"), Catch::Contains("is in both"));

  // Through the CLI: exit 1, the failing criterion named with its file and line.
  const auto [rc, out] = test::shell("suite " + file + " --seconds 3 --quiet --shard 0/3");
  CHECK(rc == 1);
  CHECK(out.find("dynablox f1@0.25") != std::string::npos);
  CHECK(out.find("FAIL (" + file + ":8)") != std::string::npos);
  CHECK(out.find("suite tiny (0/3): 1 of 3 jobs run, 0 passed, 1 failed") != std::string::npos);
}

TEST_CASE("replay: a recorded sequence scores as the live run did (KITTI and PCD layouts)",
          "[harness][replay]") {
  const std::string scenario = kSrc + "/scenarios/ci/human_04_short.yaml";
  const RunResult live = run_scenario(scenario, 4.0, "storm-ng,lvdot-nc");
  for (const char* format : {"kitti", "pcd", "pcd-compressed"}) {
    const auto dir = test::temp_dir(std::string("replay-") + format);
    const auto [rc, out] = test::shell("simulate " + scenario + " --seconds 4 --quiet --format " + format +
                                       " --out " + dir.string());
    REQUIRE(rc == 0);
    SourceInfo info;
    auto src = recorded_source(dir, info);
    CHECK(src->frames() == 40);
    CHECK(src->has_truth());
    const RunResult replayed = run_job(*src, info, detector_specs("storm-ng,lvdot-nc"));
    INFO(format);
    check_same_counts(live, replayed);
  }
}

TEST_CASE("replay: PCD files of DATA binary_compressed (PCL's writer) with a poses.csv score like binary ones",
          "[harness][replay][pcd]") {
  const std::string scenario = kSrc + "/scenarios/ci/human_04_short.yaml";
  const auto bin = test::temp_dir("replay-pcd-binary"), packed = test::temp_dir("replay-pcd-packed");
  const auto [rc, out] =
      test::shell("simulate " + scenario + " --seconds 3 --quiet --format pcd --out " + bin.string());
  REQUIRE(rc == 0);
  // The same scans re-written by PCL's PCDWriter as binary_compressed, and the poses as poses.csv
  // (stamp,x,y,z,qw,qx,qy,qz,vx_body,vy_body,vz_body: odometry.csv less its frame and w columns).
  size_t scans = 0;
  for (const auto& e : std::filesystem::directory_iterator(bin)) {
    if (e.path().extension() != ".pcd") continue;
    const auto points = common::read_pcd(e.path());
    const std::string bytes = common::encode_pcd(points, common::PcdData::binary_compressed);
    CHECK(bytes.find("DATA binary_compressed\n") != std::string::npos);
    CHECK(bytes.size() < std::filesystem::file_size(e.path()));
    test::write_text(packed / e.path().filename(), bytes);
    ++scans;
  }
  REQUIRE(scans == 30);
  std::istringstream odo(test::read_file(bin / "odometry.csv"));
  std::string poses, line;
  while (std::getline(odo, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == 15);
    for (size_t k = 1; k <= 11; ++k) poses += cells[k] + (k < 11 ? "," : "\n");
  }
  test::write_text(packed / "poses.csv", poses);
  std::filesystem::copy_file(bin / "truth.csv", packed / "truth.csv");
  SourceInfo a, b;
  auto from_bin = recorded_source(bin, a);
  auto from_packed = recorded_source(packed, b);
  REQUIRE(from_packed->frames() == 30);
  for (uint64_t k : {0, 17, 29}) {  // the very points, the very poses
    const auto fa = from_bin->get(k), fb = from_packed->get(k);
    REQUIRE(fa.frame.points.size() == fb.frame.points.size());
    CHECK(std::memcmp(fa.frame.points.data(), fb.frame.points.data(),
                      fa.frame.points.size() * sizeof(detector::FramePoint)) == 0);
    CHECK(fa.frame.T_world_sensor.matrix() == fb.frame.T_world_sensor.matrix());
  }
  from_bin = recorded_source(bin, a);
  from_packed = recorded_source(packed, b);
  check_same_counts(run_job(*from_bin, a, detector_specs("storm-ng,dynablox")),
                    run_job(*from_packed, b, detector_specs("storm-ng,dynablox")));
}

TEST_CASE("replay and run: bad input is a clear error, exit 2", "[harness][replay][errors]") {
  const auto dir = test::temp_dir("replay-bad");
  auto [rc, out] = test::shell("simulate --demo --seconds 1 --quiet --out " + dir.string());
  REQUIRE(rc == 0);
  SourceInfo info;
  CHECK_NOTHROW(recorded_source(dir, info));
  // times not increasing
  const std::string times = test::read_file(dir / "times.txt");
  std::string swapped = times;
  swapped.replace(0, swapped.find('\n'), "5.000000");
  test::write_text(dir / "times.txt", swapped);
  CHECK_THROWS_WITH(recorded_source(dir, info), Catch::Contains("times not increasing: scan 1"));
  test::write_text(dir / "times.txt", times);
  // a scan missing
  std::filesystem::remove(dir / "velodyne" / "000009.bin");
  CHECK_THROWS_WITH(recorded_source(dir, info),
                    Catch::Contains("9 scans in velodyne/, 10 lines in poses.txt, 10 in times.txt"));
  std::tie(rc, out) = test::shell("replay " + dir.string());
  CHECK(rc == 2);
  CHECK(out.find("they must agree") != std::string::npos);
  std::tie(rc, out) = test::shell("replay /nonexistent/rec");
  CHECK(rc == 2);
  CHECK(out.find("/nonexistent/rec: not a folder") != std::string::npos);
  std::tie(rc, out) = test::shell("run " + kSrc + "/scenarios/ci/box_crossing.yaml --detector storm-ng,nope");
  CHECK(rc == 2);
  CHECK(out.find("detector 'nope': allowed storm, storm-ng, dynablox, lvdot-nc") != std::string::npos);
  std::tie(rc, out) = test::shell("run /nonexistent/scenario.yaml");
  CHECK(rc == 2);
  CHECK(out.find("/nonexistent/scenario.yaml") != std::string::npos);
  std::tie(rc, out) = test::shell("suite /nonexistent/suite.yaml");
  CHECK(rc == 2);
  std::tie(rc, out) = test::shell("suite " + kSrc + "/scenarios/suites/ci.yaml --shard 3/2");
  CHECK(rc == 2);
  CHECK(out.find("--shard 3/2: expected I/N") != std::string::npos);
  // A broken results.json is named, not half-read.
  test::write_text(dir / "results.json", "{\"schema\": \"storm-sil/results/1\", \"source\": 3}");
  CHECK_THROWS_WITH(read_results(dir / "results.json"), Catch::Contains("not a results.json of storm run"));
}

TEST_CASE("storm run writes results.json and frames.csv and prints the table", "[harness][cli]") {
  const auto dir = test::temp_dir("run-cli");
  const auto [rc, out] =
      test::shell("run " + kSrc + "/scenarios/ci/box_crossing.yaml --seconds 4 --quiet --breakdown --out " +
                  dir.string());
  CHECK(rc == 0);
  CHECK(out.find("box_crossing: 40 scans (4.0 s), 20 scored after 2.0 s of burn-in") != std::string::npos);
  CHECK(out.find("storm-ng   |      1.00*   1.00*") != std::string::npos);
  CHECK(out.find("recall at 0.5 m") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "results.json"));
  CHECK(std::filesystem::exists(dir / "frames.csv"));
  const RunResult r = read_results(dir / "results.json");
  CHECK(r.detectors.size() == 4);          // all: storm, storm-ng, dynablox, lvdot-nc
  CHECK(r.detectors[1].at(0.5).tp == 20);  // storm-ng
}

TEST_CASE("a person walking below a sensor mounted at 2 m is truth and found, though the box centre is out of view",
          "[harness][mount]") {
  // A 16 x 16 m room, the sensor 2 m up; a person walks a line 6 m from it, to and fro. The box
  // centre (0.88 m up) stays 7.5-10.5 deg below the horizon, under the Mid-360's -7 deg edge; head
  // and shoulders are in view. Truth by the box centre had no truth here, and every detection of
  // the person was false.
  const auto dir = test::temp_dir("mount");
  test::write_text(dir / "high.yaml",
                   "name: high_mount\nseed: 3\nduration: 15\nburn_in: 3\nroom: {size: [16, 16, 3]}\n"
                   "sensor:\n  mount: {at: [0, 0, 2.0]}\n"
                   "actors:\n  - kind: human\n    speed: 1.2\n    path: {type: waypoints, points: [[-6, 6], [6, 6]], loop: true}\n");
  const RunResult r = run_scenario((dir / "high.yaml").string(), 15.0, "storm-ng");
  const auto& d = r.detectors.front();
  const Metrics m = d.at(0.5);
  INFO("tp " << m.tp << " fp " << m.fp << " fn " << m.fn);
  CHECK(m.tp + m.fn == r.scored_frames);  // in view in every scored frame
  CHECK(m.recall > 0.5);  // shoulders and head only, partly within 3 deg of the lower edge (no free space there)
  CHECK(m.fp == 0);
  size_t below = 0, rows = 0;
  for (const auto& row : d.rows) {
    if (row.truth_id < 0) continue;
    ++rows;
    const double horiz = row.truth_pos.head<2>().norm();
    below += std::atan2(0.88 - 2.0, horiz) * 180 / M_PI < -7.0;
  }
  CHECK(rows > 0);
  CHECK(below == rows);  // the box centre was never in view
}

TEST_CASE("criteria against another job: the difference from it at the same seed", "[harness][suite]") {
  const auto dir = test::temp_dir("against");
  const std::string file = (dir / "pair.yaml").string();
  test::write_text(file,
                   "name: pair\ndetectors: [storm-ng]\nseeds: [1, 2]\njobs:\n"
                   "  - scenario: " + kSrc + "/scenarios/ci/box_crossing.yaml\n"
                   "  - scenario: " + kSrc + "/scenarios/ci/human_04_short.yaml\n    criteria:\n"
                   "      - {detector: storm-ng, metric: recall, dist: 0.5, against: box_crossing, min: -1, max: 1}\n"
                   "      - {detector: storm-ng, metric: ms_per_scan, against: box_crossing, min: -1}\n"
                   "      - {detector: storm-ng, metric: recall, dist: 0.5, against: nope, min: -1}\n");
  SuiteOptions o;
  o.seconds = 4.0;
  o.quiet = true;
  o.out = dir / "out";
  const SuiteOutcome s = run_suite(scenarios::load_suite(file), o);
  REQUIRE(s.jobs.size() == 4);
  for (const auto& j : s.jobs) {
    if (j.job.criteria.empty()) continue;
    const auto base = std::find_if(s.jobs.begin(), s.jobs.end(), [&](const JobOutcome& x) {
      return x.result.source.name == "box_crossing" && x.job.seed == j.job.seed;
    });
    REQUIRE(base != s.jobs.end());
    REQUIRE(j.criteria.size() == 3);
    const double mine = j.result.detectors.front().at(0.5).recall, theirs = base->result.detectors.front().at(0.5).recall;
    REQUIRE(j.criteria[0].actual);
    CHECK(*j.criteria[0].actual == Approx(mine - theirs));
    CHECK(*j.criteria[0].reference == Approx(theirs));
    CHECK(j.criteria[0].pass);
    REQUIRE(j.criteria[1].actual);
    CHECK(*j.criteria[1].actual ==
          Approx(j.result.detectors.front().ms_total / base->result.detectors.front().ms_total - 1.0));
    CHECK_FALSE(j.criteria[2].actual);  // no job of that name: the criterion fails, value unknown
    CHECK_FALSE(j.criteria[2].pass);
    CHECK(j.criteria[2].describe() == "storm-ng recall@0.5 - nope >= -1");
  }
  // suite.json keeps the reference, and reads back.
  const SuiteOutcome back = read_suite(dir / "out" / "suite.json");
  CHECK(back.jobs[2].criteria[0].criterion.against == "box_crossing");
  CHECK(back.jobs[2].criteria[0].reference);
  CHECK(test::read_file(dir / "out" / "junit.xml").find("job nope (same seed) not in the results") != std::string::npos);
}

TEST_CASE("criteria versus another detector: the difference from it in the same job", "[harness][suite]") {
  const auto dir = test::temp_dir("versus");
  const std::string file = (dir / "two.yaml").string();
  test::write_text(file,
                   "name: two\ndetectors: [storm-ng, lvdot-nc]\nseeds: [1]\njobs:\n"
                   "  - scenario: " + kSrc + "/scenarios/ci/box_crossing.yaml\n    criteria:\n"
                   "      - {detector: storm-ng, metric: recall, dist: 0.5, versus: lvdot-nc, min: -1, max: 1}\n"
                   "      - {detector: storm-ng, metric: precision, dist: 0.25, versus: lvdot-nc, min: 2}\n");
  SuiteOptions o;
  o.seconds = 4.0;
  o.quiet = true;
  o.out = dir / "out";
  const SuiteOutcome s = run_suite(scenarios::load_suite(file), o);
  REQUIRE(s.jobs.size() == 1);
  const auto& j = s.jobs.front();
  REQUIRE(j.result.detectors.size() == 2);
  const auto& ng = j.result.detectors[0].name == "storm-ng" ? j.result.detectors[0] : j.result.detectors[1];
  const auto& lv = j.result.detectors[0].name == "storm-ng" ? j.result.detectors[1] : j.result.detectors[0];
  REQUIRE(j.criteria.size() == 2);
  REQUIRE(j.criteria[0].actual);
  CHECK(*j.criteria[0].actual == Approx(ng.at(0.5).recall - lv.at(0.5).recall));
  CHECK(*j.criteria[0].reference == Approx(lv.at(0.5).recall));
  CHECK(j.criteria[0].pass);
  CHECK_FALSE(j.criteria[1].pass);  // a difference of precisions cannot reach 2
  CHECK(j.criteria[1].describe() == "storm-ng precision@0.25 - lvdot-nc >= 2");
  const SuiteOutcome back = read_suite(dir / "out" / "suite.json");
  CHECK(back.jobs[0].criteria[0].criterion.versus == "lvdot-nc");
  // versus names a detector of the suite, not the criterion's own.
  test::write_text(dir / "bad.yaml", "name: bad\ndetectors: [storm-ng]\njobs:\n  - scenario: " + kSrc +
                                         "/scenarios/ci/box_crossing.yaml\n    criteria:\n"
                                         "      - {detector: storm-ng, metric: recall, dist: 0.5, versus: storm-ng, min: 0}\n");
  CHECK_THROWS_WITH(scenarios::load_suite((dir / "bad.yaml").string()),
                    Catch::Contains("versus = 'storm-ng': another detector than"));
}
