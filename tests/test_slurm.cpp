// storm slurm without a cluster: the scripts it writes, its errors, and the merge job's work and
// --resume against a stand-in sbatch that records its arguments and starts nothing (the shards are
// then run by hand, as a node would). The real Slurm: tests/slurm/slurm_test.sh (CTest slurm.array).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "sim_helpers.hpp"

namespace fs = std::filesystem;
using namespace storm;

namespace {

const std::string kSrc = STORM_SOURCE_DIR;

// A fake sbatch first on PATH: prints ids 101, 102, ... and appends its arguments to calls.txt.
struct FakeSbatch {
  fs::path dir;
  std::string old_path;
  explicit FakeSbatch(const fs::path& d) : dir(d) {
    test::write_text(dir / "sbatch",
                     "#!/bin/bash\ntouch " + (dir / "calls.txt").string() + "\nn=$(( $(wc -l < " + (dir / "calls.txt").string() + ") + 101 ))\n"
                     "echo \"$*\" >> " + (dir / "calls.txt").string() + "\necho \"$n;cluster\"\n");
    fs::permissions(dir / "sbatch", fs::perms::owner_all);
    old_path = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin";
    setenv("PATH", (dir.string() + ":" + old_path).c_str(), 1);
  }
  ~FakeSbatch() { setenv("PATH", old_path.c_str(), 1); }
  [[nodiscard]] std::string calls() const { return test::read_file(dir / "calls.txt"); }
};

std::string tiny_suite(const fs::path& dir) {
  const std::string file = (dir / "tiny.yaml").string();
  test::write_text(file, "name: tiny\ndetectors: [storm-ng]\nseeds: [1, 2, 3]\njobs:\n  - scenario: " + kSrc +
                             "/scenarios/ci/box_crossing.yaml\n    criteria:\n"
                             "      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.5}\n");
  return file;
}

}  // namespace

TEST_CASE("storm slurm --dry-run prints an array script whose #SBATCH lines come before any command",
          "[slurm]") {
  const auto dir = test::temp_dir("slurm_dry");
  const auto [rc, out] = test::shell("slurm " + tiny_suite(dir) + " --shards 3 --cpus-per-task 4 --partition cpu "
                                     "--time 1:00:00 --sbatch-arg=--mem=2G --out " + (dir / "o").string() +
                                     " --dry-run -- --seconds 2");
  INFO(out);
  REQUIRE(rc == 0);
  for (const char* line : {"#SBATCH --array=0-2\n", "#SBATCH --cpus-per-task=4\n", "#SBATCH --partition=cpu\n",
                           "#SBATCH --time=1:00:00\n", "#SBATCH --mem=2G\n", "#SBATCH --job-name=storm-tiny-merge\n"})
    CHECK(out.find(line) != std::string::npos);
  CHECK(out.find("#SBATCH --array") < out.find("set -euo pipefail"));
  CHECK(out.find("--shard \"${SLURM_ARRAY_TASK_ID}/3\" --jobs 4 --resume --quiet --out") != std::string::npos);
  CHECK(out.find("'--seconds' '2'") != std::string::npos);
  CHECK(out.find("slurm --merge") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "o"));  // nothing written
}

TEST_CASE("storm slurm: bad flags are usage errors naming the flag", "[slurm][bad-input]") {
  const auto dir = test::temp_dir("slurm_bad");
  const std::string suite = tiny_suite(dir);
  const std::string out = " --out " + (dir / "o").string();
  auto [rc, log] = test::shell("slurm " + suite + out);
  CHECK(rc == 2);
  CHECK(log.find("--shards N (N >= 1) is required") != std::string::npos);
  std::tie(rc, log) = test::shell("slurm " + suite + " --shards 2" + out + " -- --shard 0/2");
  CHECK(rc == 2);
  CHECK(log.find("--shard after --: storm slurm sets it") != std::string::npos);
  std::tie(rc, log) = test::shell("slurm " + (dir / "none.yaml").string() + " --shards 2" + out);
  CHECK(rc == 2);
  CHECK(log.find("none.yaml: no such file") != std::string::npos);
  std::tie(rc, log) = test::shell("slurm --resume " + (dir / "o").string());
  CHECK(rc == 2);
  CHECK(log.find("plan.json: cannot read the file (not a folder that storm slurm submitted)") != std::string::npos);
}

TEST_CASE("storm slurm: the merge job names the shard and its jobs without results, --resume resubmits it alone",
          "[slurm]") {
  const auto dir = test::temp_dir("slurm_fake");
  const std::string suite = tiny_suite(dir);
  const FakeSbatch fake(dir);
  const fs::path o = dir / "o";
  auto [rc, log] = test::shell("slurm " + suite + " --shards 2 --out " + o.string() + " -- --seconds 3");
  INFO(log);
  REQUIRE(rc == 0);
  CHECK(log.find("submitted: job array 101 (2 of 2 shards: 0,1), merge job 102 (afterany:101)") != std::string::npos);
  CHECK(fake.calls().find("--dependency=afterany:101") != std::string::npos);
  std::tie(rc, log) = test::shell("slurm " + suite + " --shards 2 --out " + o.string());
  CHECK(rc == 2);  // a folder holds one submitted run
  CHECK(log.find("already holds a submitted run") != std::string::npos);

  // Shard 0 runs on its node; shard 1 never does.
  std::tie(rc, log) = test::shell("suite " + suite + " --shard 0/2 --resume --quiet --seconds 3 --out " + (o / "shards" / "0").string());
  std::tie(rc, log) = test::shell("slurm --merge " + o.string());
  CHECK(rc == 1);
  CHECK(log.find("shard 1 of 2 (Slurm job 101_1) did not finish: 1 without results: box_crossing-s2") != std::string::npos);
  CHECK(log.find("1 of 2 shards missing") != std::string::npos);
  CHECK_FALSE(fs::exists(o / "suite.json"));

  std::tie(rc, log) = test::shell("slurm --resume " + o.string());
  CHECK(rc == 0);
  CHECK(log.find("submitted: job array 103 (1 of 2 shards: 1), merge job 104 (afterany:103)") != std::string::npos);
  CHECK(fake.calls().find("--array=1 ") != std::string::npos);
  std::tie(rc, log) = test::shell("suite " + suite + " --shard 1/2 --resume --quiet --seconds 3 --out " + (o / "shards" / "1").string());
  std::tie(rc, log) = test::shell("slurm --merge " + o.string());
  CHECK(rc == 0);
  CHECK(log.find("suite tiny (merged): 3 of 3 jobs run, 3 passed, 0 failed") != std::string::npos);
  // The merged jobs are a one-machine run's, byte for byte.
  std::tie(rc, log) = test::shell("suite " + suite + " --quiet --seconds 3 --out " + (dir / "local").string());
  for (const char* id : {"box_crossing-s1", "box_crossing-s2", "box_crossing-s3"})
    for (const char* f : {"results.json", "frames.csv"})
      CHECK(test::read_file(o / "jobs" / id / f) == test::read_file(dir / "local" / "jobs" / id / f));
}

TEST_CASE("storm merge checks criteria 'against' a job of another shard on the joined jobs", "[slurm][suite]") {
  const auto dir = test::temp_dir("slurm_against");
  const std::string file = (dir / "two.yaml").string();
  test::write_text(file, "name: two\ndetectors: [storm-ng]\nseeds: [1]\njobs:\n  - scenario: " + kSrc +
                             "/scenarios/ci/box_crossing.yaml\n  - scenario: " + kSrc +
                             "/scenarios/ci/human_04_short.yaml\n    criteria:\n"
                             "      - {detector: storm-ng, metric: recall, dist: 0.5, against: box_crossing, min: -1.0}\n");
  for (int i = 0; i < 2; ++i) {  // box_crossing is shard 0's job, human_04_short shard 1's
    const auto [rc, log] = test::shell(fmt::format("suite {} --shard {}/2 --seconds 3 --quiet --out {}", file, i,
                                                   (dir / std::to_string(i)).string()));
    INFO(log);
    CHECK(rc == i);  // alone, shard 1 cannot check its criterion
    if (i == 1) CHECK(log.find("recall@0.5 - box_crossing") != std::string::npos);
  }
  const auto [rc, log] = test::shell(fmt::format("merge {} {} --out {}", (dir / "0").string(), (dir / "1").string(),
                                                 (dir / "merged").string()));
  INFO(log);
  CHECK(rc == 0);
  CHECK(log.find("2 of 2 jobs run, 2 passed, 0 failed") != std::string::npos);
}

TEST_CASE("storm slurm sweep: the array script run as each node runs it, then the merge job prints the tables",
          "[slurm]") {
  const auto dir = test::temp_dir("slurm_sweep");
  const std::string suite = tiny_suite(dir);
  const FakeSbatch fake(dir);
  const fs::path o = dir / "o";
  auto [rc, log] = test::shell("slurm sweep " + suite + " --shards 2 --cpus-per-task 1 --out " + o.string() +
                               " -- --seconds 3 --seeds 1,2");
  REQUIRE(rc == 0);
  for (int i = 0; i < 2; ++i) {  // what slurmd does: the script, with the task's id in its environment
    const std::string cmd = fmt::format("SLURM_ARRAY_TASK_ID={} bash {} > {} 2>&1", i, (o / "slurm" / "shards.sbatch").string(),
                                        (dir / fmt::format("shard{}.log", i)).string());
    CHECK(std::system(cmd.c_str()) == 0);
  }
  CHECK(fs::exists(o / "shards" / "1" / "jobs" / "box_crossing-s2" / "results.json"));
  std::tie(rc, log) = test::shell("slurm --merge " + o.string());
  INFO(log);
  CHECK(rc == 0);
  CHECK(log.find("Table I: box among static obstacles") != std::string::npos);
  CHECK(log.find("(" + (fs::path(kSrc) / "scenarios/ci/box_crossing.yaml").string() + ", seeds 1,2)") !=
        std::string::npos);
  CHECK(log.find("Table III: runtime") != std::string::npos);
}
