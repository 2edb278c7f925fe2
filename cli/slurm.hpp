#pragma once
// storm slurm (slurm.cpp, slurm_plan.cpp): a suite, sweep or dataset as a Slurm job array of
// shards and a merge job after it, the plan kept in OUT/slurm/plan.json for --resume and the merge.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace storm::cli::slurm {

struct Submission {
  std::string array_job, merge_job;  // Slurm job ids
  std::vector<size_t> shards;        // the array's task ids
};

struct Plan {
  std::string verb;                  // suite | sweep | dataset
  std::string file;                  // the suite or recipe, absolute
  size_t shards = 1;
  std::vector<std::string> args;     // passed to every shard's verb (after `--`)
  size_t cpus_per_task = 2;
  std::string partition, time;       // empty: the cluster's defaults
  std::vector<std::string> sbatch_args;
  std::string storm;                 // the storm binary the jobs run, absolute
  std::string workdir;               // where the jobs start (relative paths in args)
  std::string out;                   // absolute
  std::vector<Submission> submissions;

  [[nodiscard]] std::filesystem::path slurm_dir() const { return std::filesystem::path(out) / "slurm"; }
  [[nodiscard]] std::filesystem::path shard_dir(size_t i) const;  // a suite's or sweep's shard output
};

void write_plan(const Plan& p);
/// OUT/slurm/plan.json; InputError naming the file when it is missing or not a plan.
Plan read_plan(const std::filesystem::path& out);

/// The job array's and the merge job's batch scripts.
std::string shards_script(const Plan& p);
std::string merge_script(const Plan& p);

struct Missing {
  size_t shard = 0;
  std::vector<std::string> items;  // jobs (suite, sweep) or sequences (dataset) without results
};
/// The shards that did not finish: a suite's or sweep's without its suite.json (written last), a
/// dataset's with a sequence not complete (its poses.txt is written last).
std::vector<Missing> missing_shards(const Plan& p);
/// "5_1", the Slurm job of shard i in the latest submission that ran it ("" when none).
std::string shard_job(const Plan& p, size_t i);

/// The merge job's work (storm slurm --merge OUT): names what is missing and returns 1, else joins
/// the shards as the verb does on one machine and returns its exit code.
int merge(const std::filesystem::path& out);

}  // namespace storm::cli::slurm
