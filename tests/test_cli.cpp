// The CLI's verbs and help, through the binary.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <tuple>

#include "sim_helpers.hpp"

using storm::test::shell;

TEST_CASE("storm demo prints a line per scan and the scored table", "[cli]") {
  const auto [rc, out] = shell("demo --seconds 3 --per-scan");
  CHECK(rc == 0);
  CHECK(out.find("frame  stamp[s]  points on-actors  sim ms  storm tracks/ms storm-ng tracks/ms") !=
        std::string::npos);
  CHECK(out.find("demo: 30 scans (3.0 s), 10 scored after 2.0 s of burn-in") != std::string::npos);
  CHECK(out.find("|  Precision  Recall     F1   PosErr |") != std::string::npos);
  CHECK(out.find("storm-ng   |      1.00*   1.00*  1.00*") != std::string::npos);  // the box is found
  CHECK(out.find("\ndynablox   |") != std::string::npos);
  CHECK(out.find("\nlvdot-nc   |") != std::string::npos);
  const auto [rc2, out2] = shell("demo --seconds 1");  // shorter than the burn-in
  CHECK(rc2 == 2);
  CHECK(out2.find("--burn-in 2: allowed 0 <= burn-in < the run's 1 s") != std::string::npos);
}

TEST_CASE("errors name the bad value and point to --help", "[cli][errors]") {
  auto [rc, out] = shell("simulate --demo --seconds 0 --out /tmp/never");
  CHECK(rc == 2);
  CHECK(out.find("--seconds 0: allowed 0.1 <= seconds <= 3600") != std::string::npos);
  CHECK(out.find("storm simulate --help") != std::string::npos);
  std::tie(rc, out) = shell("simulate --demo --out /proc/forbidden/dir");
  CHECK(rc == 2);
  CHECK(out.find("/proc/forbidden") != std::string::npos);
  std::tie(rc, out) = shell("nope");
  CHECK(rc == 2);
  CHECK(out.find("unknown verb 'nope'") != std::string::npos);
}

TEST_CASE("storm scenario check and show", "[cli][scenarios]") {
  const std::string dir = std::string(STORM_SOURCE_DIR) + "/scenarios";
  auto [rc, out] = shell("scenario check " + dir + "/paper/humans_04.yaml " + dir + "/suites/ci.yaml");
  CHECK(rc == 0);
  CHECK(out.find("ok   " + dir + "/paper/humans_04.yaml: humans_04: 10 x 10 x 3 m room, 4 obstacles") !=
        std::string::npos);
  CHECK(out.find("suite ci, 5 jobs x 2 seeds x 4 detectors") != std::string::npos);
  const std::string bad = "/tmp/storm-test-bad-" + std::to_string(::getpid()) + ".yaml";
  { std::ofstream(bad) << "name: bad\nactors:\n  - kind: human\n    speeed: 1.0\n"; }
  std::tie(rc, out) = shell("scenario check " + bad + " " + dir + "/paper/humans_04.yaml");
  CHECK(rc == 2);  // one bad file fails the check, the others are still checked
  CHECK(out.find("FAIL " + bad + ":4: unknown key 'speeed'") != std::string::npos);
  CHECK(out.find("ok   " + dir + "/paper/humans_04.yaml") != std::string::npos);
  std::remove(bad.c_str());
  const std::string png = "/tmp/storm-test-top-" + std::to_string(::getpid()) + ".png";
  std::tie(rc, out) = shell("scenario show " + dir + "/stress/human_behind_table.yaml --png " + png);
  CHECK(rc == 0);
  std::ifstream in(png, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  CHECK(std::string(sig + 1, 3) == "PNG");
  std::remove(png.c_str());
}

TEST_CASE("storm simulate SCENARIO writes the scenario's scans", "[cli][scenarios]") {
  const std::string out_dir = "/tmp/storm-test-simscen-" + std::to_string(::getpid());
  const auto [rc, out] = shell("simulate " + std::string(STORM_SOURCE_DIR) +
                               "/scenarios/ci/box_crossing.yaml --seconds 1 --quiet --out " + out_dir);
  CHECK(rc == 0);
  CHECK(out.find("box_crossing: 10 scans (1.0 s simulated)") != std::string::npos);
  std::ifstream truth(out_dir + "/truth.csv");
  size_t lines = 0;
  for (std::string l; std::getline(truth, l);) ++lines;
  CHECK(lines == 11);  // header + one box in each of 10 scans
  std::system(("rm -rf " + out_dir).c_str());
}
