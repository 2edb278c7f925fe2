// External detectors: the exec protocol (binary through the C++ example client, text through the
// Python ones), faults of a client failing only its own job, and recorded detections scored again.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "harness/results.hpp"
#include "harness/run.hpp"
#include "harness/source.hpp"
#include "harness/suite.hpp"
#include "scenarios/loader.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::harness;

namespace {

const std::string kSrc = STORM_SOURCE_DIR;
const std::string kClient = STORM_EXEC_CLIENT;  // harness/clients/builtin_client.cpp, built
const std::string kFaulty = kSrc + "/tests/clients/faulty_client.py";

RunResult run(const std::string& scenario, double seconds, const std::string& detectors, double timeout = 10) {
  SourceInfo info;
  auto src = simulated_source(scenario, std::nullopt, seconds, info);
  SpecOptions so;
  so.exec_timeout = timeout;
  return run_job(*src, info, detector_specs(detectors, so));
}

void require_same_scores(const DetectorResult& a, const DetectorResult& b) {
  for (int k = 0; k < kCurvePoints; ++k) {
    const auto& ca = a.curve[static_cast<size_t>(k)];
    const auto& cb = b.curve[static_cast<size_t>(k)];
    INFO("DistThresh " << curve_threshold(k));
    CHECK(ca.tp == cb.tp);
    CHECK(ca.fp == cb.fp);
    CHECK(ca.fn == cb.fn);
    CHECK(ca.err_sum == cb.err_sum);  // exact: same positions to the bit
  }
  REQUIRE(a.rows.size() == b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    CHECK(a.rows[i].truth_id == b.rows[i].truth_id);
    CHECK(a.rows[i].det_id == b.rows[i].det_id);
    CHECK(a.rows[i].distance == b.rows[i].distance);
  }
}

/// A suite of two jobs (8 and 15 frames) with one faulty client that misbehaves at frame 10, so
/// that only the second job meets the fault.
SuiteOutcome faulty_suite(const std::string& mode, double timeout = 10,
                          std::filesystem::path* out_dir = nullptr) {
  const auto dir = test::temp_dir("faulty_" + mode);
  std::ifstream in(kSrc + "/scenarios/ci/box_crossing.yaml");
  std::string base((std::istreambuf_iterator<char>(in)), {});
  const auto with = [&](const std::string& name, const std::string& duration) {
    std::string s = base;
    s.replace(s.find("name: box_crossing"), 18, "name: " + name);
    s.replace(s.find("duration: 10.0"), 14, "duration: " + duration + "\nburn_in: 0.2");
    return s;
  };
  test::write_text(dir / "short.yaml", with("short", "0.8"));
  test::write_text(dir / "long.yaml", with("long", "1.5"));
  test::write_text(dir / "suite.yaml", "name: faulty\ndetectors: [\"exec:" + kFaulty + ":" + mode +
                                           " 10\"]\njobs:\n  - scenario: short.yaml\n  - scenario: long.yaml\n");
  SuiteOptions o;
  o.jobs = 2;
  o.quiet = true;
  o.exec_timeout = timeout;
  o.out = dir / "out";
  if (out_dir) *out_dir = o.out;
  return run_suite(scenarios::load_suite((dir / "suite.yaml").string()), o);
}

}  // namespace

TEST_CASE("the C++ example client wrapping storm-ng scores exactly as storm-ng in process", "[external]") {
  const auto r = run(kSrc + "/scenarios/ci/box_crossing.yaml", 6.0, "storm-ng,exec:" + kClient + ":storm-ng");
  REQUIRE(r.detectors.size() == 2);
  REQUIRE(r.detectors[0].at(0.5).tp > 20);  // the scene has something to find
  require_same_scores(r.detectors[0], r.detectors[1]);
  CHECK(r.detectors[1].ms_total > 0);  // its latency is measured like the built-ins'
  CHECK(r.detectors[1].config_source == "exec: " + kClient + " storm-ng");
}

TEST_CASE("the Python example client in text mode finds the crossing box", "[external]") {
  const auto r = run(kSrc + "/scenarios/ci/box_crossing.yaml", 6.0,
                     "exec:" + kSrc + "/harness/clients/example_client.py");
  const Metrics m = r.detectors[0].at(0.5);
  CHECK(m.recall > 0.7);
  CHECK(m.precision > 0.7);
}

TEST_CASE("a faulty client fails its own job with a message naming the frame, the other job passes",
          "[external]") {
  const auto check = [](const SuiteOutcome& s, const std::string& expected) {
    REQUIRE(s.jobs.size() == 2);
    CHECK(s.jobs[0].pass());  // 8 frames: never meets the fault
    CHECK(s.jobs[0].error.empty());
    CHECK_FALSE(s.jobs[1].pass());
    INFO(s.jobs[1].error);
    CHECK(s.jobs[1].error.find("frame 10 (stamp") != std::string::npos);
    CHECK(s.jobs[1].error.find(expected) != std::string::npos);
    CHECK(s.failed() == 1);
  };
  SECTION("crash") { check(faulty_suite("crash"), "the program exited with status 3"); }
  // 2 s: the healthy job's frames must stay well inside it on a loaded machine (0.5 s failed once
  // under ASan with three fuzzers beside it).
  SECTION("hang") { check(faulty_suite("hang", 2.0), "no answer within 2 s"); }
  SECTION("garbage") {
    check(faulty_suite("garbage"), "expected the line 'detections 10 ");
    CHECK(faulty_suite("garbage").jobs[1].error.find("got 'hello world'") != std::string::npos);
  }
  SECTION("wrong frame") { check(faulty_suite("wrong"), "it answered for frame 11, expected frame 10"); }
  SECTION("nan") { check(faulty_suite("nan"), "got '7 nan 0 0'"); }
  SECTION("the first job's results are written, the failed job's are not") {
    std::filesystem::path out;
    const auto s = faulty_suite("crash", 10, &out);
    CHECK(std::filesystem::exists(out / "jobs" / s.jobs[0].job.id / "results.json"));
    CHECK_FALSE(std::filesystem::exists(out / "jobs" / s.jobs[1].job.id / "results.json"));
  }
}

TEST_CASE("a client that breaks the handshake fails at start", "[external]") {
  const std::string scen = kSrc + "/scenarios/ci/box_crossing.yaml";
  CHECK_THROWS_WITH(run(scen, 1.0, "exec:" + kFaulty + ":nohello 0"),
                    Catch::Contains("at start: the program exited with status 0 before writing its hello line"));
  CHECK_THROWS_WITH(run(scen, 1.0, "exec:" + kFaulty + ":badhello 0"),
                    Catch::Contains("it speaks protocol version 9; this harness speaks version 1"));
  CHECK_THROWS_AS(run(scen, 1.0, "exec:" + kSrc + "/no/such/client"), InputError);
  CHECK_THROWS_WITH(run(scen, 1.0, "exec:" + kSrc + "/README.md"), Catch::Contains("is not an executable file"));
}

TEST_CASE("recorded detections written by a run and scored again reproduce its numbers", "[external]") {
  const std::string scen = kSrc + "/scenarios/ci/box_crossing.yaml";
  const auto dir = test::temp_dir("recorded");
  const auto first = run(scen, 6.0, "storm-ng,dynablox");
  write_results(dir, first);
  for (const auto& d : first.detectors) {
    SourceInfo info;
    auto src = simulated_source(scen, std::nullopt, 6.0, info);
    DetectorSpec s;
    s.name = d.name;
    s.recorded = read_detections_csv((dir / "detections" / (d.name + ".csv")).string());
    const auto again = run_job(*src, info, {s});
    INFO(d.name);
    require_same_scores(d, again.detectors[0]);
    CHECK(s.recorded->unused_rows() == 0);
  }
  // And through the CLI: the same table.
  const auto shell = test::shell("score " + scen + " --seconds 6 --quiet --detections " +
                                 (dir / "detections" / "storm-ng.csv").string() + " --name mine --detector storm-ng");
  const std::string& out = shell.second;
  INFO(out);
  REQUIRE(shell.first == 0);
  const auto row = [&](const std::string& name) {
    const size_t a = out.find("\n" + name + " ");
    REQUIRE(a != std::string::npos);
    std::string line = out.substr(out.find('|', a), out.find('\n', a + 1) - out.find('|', a));
    line.erase(std::remove(line.begin(), line.end(), '*'), line.end());
    return line;
  };
  CHECK(row("mine") == row("storm-ng"));
}

TEST_CASE("bad recorded-detection files are rejected naming the file, line and column", "[external]") {
  const auto dir = test::temp_dir("bad_detections");
  const auto bad = [&](const std::string& text) {
    test::write_text(dir / "d.csv", text);
    try {
      read_detections_csv((dir / "d.csv").string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK_THAT(bad("stamp,id,x,y\n"), Catch::Contains("d.csv:1: the header has no column 'z'"));
  CHECK_THAT(bad("stamp,id,x,y,z\n0.1,1,0,0,0\n0.2,1,nan,0,0\n"),
             Catch::Contains("d.csv:3: column 'x': 'nan' is not a finite number"));
  CHECK_THAT(bad("stamp,id,x,y,z\n0.1,1,0,0\n"), Catch::Contains("d.csv:2: 4 fields, the header has 5"));
  CHECK_THAT(bad("stamp,id,x,y,z\n0.1,-1,0,0,0\n"), Catch::Contains("column 'id': -1 is not an integer"));
  CHECK_THAT(bad(""), Catch::Contains("empty"));
  CHECK_THAT(bad("stamp,id,x,y,z,x\n0.1,1,0,0,0,0\n"), Catch::Contains("d.csv:1: the header names column 'x' twice"));  // fuzz_detections found it
  CHECK_THAT(bad("stamp,id,x,y,z,min_x\n"), Catch::Contains("'min_y' is missing"));
  CHECK_THROWS_WITH(read_detections_csv((dir / "none.csv").string()), Catch::Contains("cannot read"));

  const std::string scen = kSrc + "/scenarios/ci/box_crossing.yaml";
  CHECK(test::shell("score " + scen + " --detections " + (dir / "none.csv").string() + " --name x").first == 2);
  CHECK(test::shell("score " + scen + " --detections " + (dir / "d.csv").string()).first == 2);  // no --name
  CHECK(test::shell("run " + scen + " --detector exec:/no/such/program").first == 2);
  CHECK(test::shell("run " + scen + " --detector storm-ng --exec-timeout 0").first == 2);
}

TEST_CASE("storm run exits 1 when an external detector fails its job", "[external]") {
  const auto [rc, out] =
      test::shell("run " + kSrc + "/scenarios/ci/box_crossing.yaml --seconds 1.5 --burn-in 0.5 --quiet --detector 'exec:" + kFaulty +
                  ":crash 3'");
  INFO(out);
  CHECK(rc == 1);
  CHECK_THAT(out, Catch::Contains("frame 3 (stamp") && Catch::Contains("exited with status 3"));
}
