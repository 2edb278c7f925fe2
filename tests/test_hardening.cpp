// Hardening: identical bytes from identical runs whatever the parallelism, and outputs that survive
// SIGKILL: a killed storm suite / dataset / train resumed with --resume ends with the same files as
// an uninterrupted run, and no file under its final name is ever half written.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "harness/suite.hpp"
#include "scenarios/loader.hpp"
#include "common/atomic_file.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::harness;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = STORM_SOURCE_DIR;

/// The files that must not differ between identical runs: everything but run.json (times, command
/// line), suite.json and junit.xml (wall times).
std::map<std::string, std::string> scores(const fs::path& dir) {
  auto t = test::tree(dir);
  for (auto it = t.begin(); it != t.end();) {
    const std::string name = fs::path(it->first).filename().string();
    it = name == "run.json" || name == "suite.json" || name == "junit.xml" ? t.erase(it) : std::next(it);
  }
  return t;
}

/// Files a killed writer may leave: temporaries, never under a final name.
size_t temporaries(const fs::path& dir) {
  size_t n = 0;
  for (const auto& [name, bytes] : test::tree(dir)) n += common::is_temporary_name(fs::path(name).filename().string());
  return n;
}

void require_same(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  REQUIRE(a.size() == b.size());
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib) {
    INFO(ia->first);
    REQUIRE(ia->first == ib->first);
    CHECK(ia->second == ib->second);
  }
}

std::string write_suite_file(const fs::path& dir, const std::string& detectors) {
  test::write_text(dir / "suite.yaml", "name: determinism\ndetectors: [" + detectors +
                                           "]\nseeds: [1, 2]\njobs:\n  - scenario: " + kSrc +
                                           "/scenarios/ci/human_04_short.yaml\n  - scenario: " + kSrc +
                                           "/scenarios/ci/box_crossing.yaml\n");
  return (dir / "suite.yaml").string();
}

}  // namespace

TEST_CASE("the same suite and seeds give byte-identical results with --jobs 1, again, and --jobs 2",
          "[hardening][determinism]") {
  const auto dir = test::temp_dir("determinism");
  const auto suite = scenarios::load_suite(write_suite_file(dir, "storm, storm-ng, dynablox, lvdot-nc"));
  std::vector<std::map<std::string, std::string>> runs;
  for (const auto& [name, jobs] : {std::pair{"a", 1}, std::pair{"b", 1}, std::pair{"c", 2}}) {
    SuiteOptions o;
    o.out = dir / name;
    o.jobs = static_cast<size_t>(jobs);
    o.seconds = 3.0;
    o.quiet = true;
    REQUIRE(run_suite(suite, o).jobs.size() == 4);
    runs.push_back(scores(o.out));
  }
  CHECK(runs[0].size() == 4 * (2 + 4));  // per job: results.json, frames.csv, 4 detections/*.csv
  require_same(runs[0], runs[1]);
  require_same(runs[0], runs[2]);
}

TEST_CASE("storm suite killed at any moment and resumed ends with the uninterrupted run's files",
          "[hardening][resume]") {
  const auto dir = test::temp_dir("kill_suite");
  const std::string suite = write_suite_file(dir, "storm-ng, dynablox");
  const std::string ref = (dir / "ref").string();
  REQUIRE(test::shell(fmt::format("suite {} --seconds 4 --jobs 2 --quiet --out {}", suite, ref)).first == 0);
  const auto expected = scores(ref);
  size_t killed = 0;
  for (const double at : {0.3, 0.9, 1.6, 2.4}) {  // before, inside and between the jobs
    const std::string out = (dir / fmt::format("k{}", at)).string();
    killed += test::kill_after(fmt::format("suite {} --seconds 4 --jobs 2 --quiet --out {}", suite, out), at);
    const auto [rc, log] = test::shell(fmt::format("suite {} --seconds 4 --jobs 2 --quiet --resume --out {}", suite, out));
    INFO(at << " s: " << log);
    REQUIRE(rc == 0);
    require_same(scores(out), expected);
    CHECK(temporaries(out) == 0);
  }
  CHECK(killed >= 2);  // the kills hit a running suite, not a finished one
}

TEST_CASE("storm dataset and storm train killed and resumed end with the uninterrupted outputs",
          "[hardening][resume]") {
  const auto dir = test::temp_dir("kill_models");
  test::write_text(dir / "recipe.yaml", "name: tiny\nseconds: 1.0\nsplits:\n  train:\n    - {scenario: " + kSrc +
                                            "/scenarios/ci/human_04_short.yaml, seeds: [5, 7]}\n  val:\n"
                                            "    - {scenario: " +
                                            kSrc + "/scenarios/ci/human_04_short.yaml, seeds: [6]}\n");
  const std::string recipe = (dir / "recipe.yaml").string();
  const std::string ref = (dir / "ref").string();
  REQUIRE(test::shell(fmt::format("dataset {} --quiet --out {}", recipe, ref)).first == 0);
  const auto expected = test::tree(ref);
  for (const double at : {0.2, 0.6}) {
    const std::string out = (dir / fmt::format("d{}", at)).string();
    test::kill_after(fmt::format("dataset {} --quiet --out {}", recipe, out), at);
    const auto [rc, log] = test::shell(fmt::format("dataset {} --quiet --resume --out {}", recipe, out));
    INFO(at << " s: " << log);
    REQUIRE(rc == 0);
    require_same(test::tree(out), expected);
  }
  // Training: 3 epochs straight, or killed and resumed (the checkpoint after each epoch), with thinned
  // movers (--thin-movers) and shifted grids (--shift-grid), whose draws a resumed run must make again.
  const std::string model = (dir / "ref.pt").string();
  REQUIRE(test::shell(fmt::format("train {} --epochs 3 --threads 1 --thin-movers 0.5 --shift-grid 1 --quiet --out {}", ref, model)).first == 0);
  for (const double at : {1.5, 4.0}) {
    const std::string out = (dir / fmt::format("m{}.pt", at)).string();
    test::kill_after(fmt::format("train {} --epochs 3 --threads 1 --thin-movers 0.5 --shift-grid 1 --quiet --out {}", ref, out), at);
    const auto [rc, log] = test::shell(fmt::format("train {} --epochs 3 --threads 1 --thin-movers 0.5 --shift-grid 1 --quiet --resume --out {}", ref, out));
    INFO(at << " s: " << log);
    REQUIRE(rc == 0);
    CHECK(test::read_file(out) == test::read_file(model));
    CHECK(temporaries(dir) == 0);
  }
}
