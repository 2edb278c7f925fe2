// The harness: jobs, results files, suites, shards, merging, criteria (replay: test_replay.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "detector/detector.hpp"
#include "harness/results.hpp"
#include "harness/run.hpp"
#include "harness/source.hpp"
#include "harness/suite.hpp"
#include "scenarios/loader.hpp"
#include "run_helpers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::harness;
using Eigen::Vector3d;
using test::check_same_counts;
using test::run_scenario;

namespace {

const std::string kSrc = STORM_SOURCE_DIR;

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
  CHECK(r.detectors.size() == 5);          // all: storm, storm-ng, dynablox, lvdot-nc, lvdot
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
  // The sensitive STORM NG (clusters of 3 points): the fitted one's 20-point floor (issue 34) is
  // above what shoulders and a head give at 6 m, so it finds nobody here.
  const std::string sensitive = std::string(STORM_SOURCE_DIR) + "/detector/configs/storm-ng-sensitive.yaml";
  const RunResult r = run_scenario((dir / "high.yaml").string(), 15.0, "storm-ng", sensitive);
  CHECK(run_scenario((dir / "high.yaml").string(), 15.0, "storm-ng").detectors.front().at(0.5).recall < 0.2);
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

TEST_CASE("storm-oracle: storm-ng with every visible mover's truth as 2D detections finds more", "[harness][fusion]") {
  // Among 31 obstacles storm-ng misses visible people whose confirmed tracks are coasting; the
  // ground truth's 2D detections recover some of them through Algorithm 1. Were truth_2d not
  // fed, the oracle would be storm-ng to the last count.
  const RunResult r = run_scenario(kSrc + "/scenarios/paper/humans_31.yaml", 12.0, "storm-ng,storm-oracle");
  REQUIRE(r.detectors.size() == 2);
  const auto ng = r.detectors[0].at(0.25, Scoring::paper), oracle = r.detectors[1].at(0.25, Scoring::paper);
  CHECK(oracle.tp > ng.tp);
  CHECK(oracle.tp + oracle.fn == ng.tp + ng.fn);
  // It is a diagnostic: not one of `all`, and it refuses a source without truth.
  const auto& all = detector::available_detectors();
  CHECK(std::find(all.begin(), all.end(), "storm-oracle") == all.end());
  auto oracle_alone = detector::make_detector("storm-oracle");
  detector::Frame f;
  CHECK_THROWS_WITH(oracle_alone->process(f), Catch::Contains("needs ground truth"));
}
