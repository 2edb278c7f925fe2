// storm slurm's plan (OUT/slurm/plan.json), its batch scripts, what a run left missing, and the
// merge job's work.
#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli.hpp"
#include "cli/dataset.hpp"
#include "cli/options.hpp"
#include "cli/slurm.hpp"
#include "cli/suite_flags.hpp"
#include "common/atomic_file.hpp"
#include "harness/errors.hpp"
#include "harness/suite.hpp"
#include "scenarios/loader.hpp"

namespace storm::cli::slurm {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using harness::InputError;

fs::path Plan::shard_dir(size_t i) const { return fs::path(out) / "shards" / std::to_string(i); }

void write_plan(const Plan& p) {
  json j;
  j["schema"] = "storm-sil/slurm/1";
  j["verb"] = p.verb;
  j["file"] = p.file;
  j["shards"] = p.shards;
  j["args"] = p.args;
  j["cpus_per_task"] = p.cpus_per_task;
  j["partition"] = p.partition;
  j["time"] = p.time;
  j["sbatch_args"] = p.sbatch_args;
  j["storm"] = p.storm;
  j["workdir"] = p.workdir;
  j["out"] = p.out;
  json subs = json::array();
  for (const auto& s : p.submissions) subs.push_back({{"array_job", s.array_job}, {"merge_job", s.merge_job}, {"shards", s.shards}});
  j["submissions"] = subs;
  common::ensure_writable_dir(p.slurm_dir());
  common::write_file_atomic(p.slurm_dir() / "plan.json", j.dump(2) + "\n");
}

Plan read_plan(const fs::path& out) {
  const fs::path file = out / "slurm" / "plan.json";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the file (not a folder that storm slurm submitted)", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    const json j = json::parse(ss.str());
    if (j.value("schema", std::string()) != "storm-sil/slurm/1")
      throw InputError(fmt::format("{}: not a plan of storm slurm (schema storm-sil/slurm/1)", file.string()));
    Plan p;
    p.verb = j.at("verb").get<std::string>();
    p.file = j.at("file").get<std::string>();
    p.shards = j.at("shards").get<size_t>();
    p.args = j.at("args").get<std::vector<std::string>>();
    p.cpus_per_task = j.at("cpus_per_task").get<size_t>();
    p.partition = j.at("partition").get<std::string>();
    p.time = j.at("time").get<std::string>();
    p.sbatch_args = j.at("sbatch_args").get<std::vector<std::string>>();
    p.storm = j.at("storm").get<std::string>();
    p.workdir = j.at("workdir").get<std::string>();
    p.out = j.at("out").get<std::string>();
    for (const auto& s : j.at("submissions"))
      p.submissions.push_back({s.at("array_job").get<std::string>(), s.at("merge_job").get<std::string>(),
                               s.at("shards").get<std::vector<size_t>>()});
    return p;
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: not a plan of storm slurm: {}", file.string(), e.what()));
  }
}

namespace {

std::string quote(const std::string& s) {  // for bash: single quotes, ' as '\''
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The #SBATCH lines (sbatch reads them only before the first command) and bash's strict mode.
std::string header(const Plan& p, const std::string& name, const std::string& output, size_t cpus,
                   const std::string& more = "") {
  std::string h = "#!/bin/bash\n";
  h += fmt::format("# Written by storm slurm for `storm {} {}` in {} shards (OUT/slurm/plan.json).\n", p.verb,
                   p.file, p.shards);
  h += fmt::format("#SBATCH --job-name={}\n#SBATCH --cpus-per-task={}\n", name, cpus);
  h += fmt::format("#SBATCH --output={}\n#SBATCH --chdir={}\n", output, p.workdir);
  if (!p.partition.empty()) h += fmt::format("#SBATCH --partition={}\n", p.partition);
  if (!p.time.empty()) h += fmt::format("#SBATCH --time={}\n", p.time);
  for (const auto& a : p.sbatch_args) h += fmt::format("#SBATCH {}\n", a);
  return h + more + "set -euo pipefail\n";
}

std::string job_name(const Plan& p) { return "storm-" + fs::path(p.file).stem().string(); }

}  // namespace

std::string shards_script(const Plan& p) {
  std::string s = header(p, job_name(p), (p.slurm_dir() / "logs" / "shard-%a-%A.out").string(), p.cpus_per_task,
                         fmt::format("#SBATCH --array=0-{}\n# (storm slurm --resume submits this script again with "
                                     "--array naming only the missing shards)\n",
                                     p.shards - 1));
  std::string cmd = fmt::format("exec {} {} {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\"", quote(p.storm), p.verb,
                                quote(p.file), p.shards);
  if (p.verb == "dataset") {
    cmd += fmt::format(" --quiet --out {}", quote(p.out));  // every shard's sequences in the one dataset
  } else {  // each shard its own folder; --resume keeps the jobs a cancelled attempt finished
    cmd += fmt::format(" --jobs {} --resume --quiet --out {}\"/${{SLURM_ARRAY_TASK_ID}}\"", p.cpus_per_task,
                       quote((fs::path(p.out) / "shards").string()));
  }
  for (const auto& a : p.args) cmd += " " + quote(a);
  return s + cmd + "\n";
}

std::string merge_script(const Plan& p) {
  return header(p, job_name(p) + "-merge", (p.slurm_dir() / "logs" / "merge-%j.out").string(), 1) +
         fmt::format("exec {} slurm --merge {}\n", quote(p.storm), quote(p.out));
}

namespace {

// The seeds of `--seeds X` / `--seeds=X` among a verb's arguments (none: the suite's).
std::optional<std::vector<uint64_t>> seeds_in(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--seeds" && i + 1 < args.size()) return seeds_flag(args[i + 1]);
    if (args[i].rfind("--seeds=", 0) == 0) return seeds_flag(args[i].substr(8));
  }
  return std::nullopt;
}

}  // namespace

std::vector<Missing> missing_shards(const Plan& p) {
  std::vector<Missing> out(p.shards);
  for (size_t i = 0; i < p.shards; ++i) out[i].shard = i;
  std::vector<bool> done(p.shards, true);
  if (p.verb == "dataset") {
    const auto seqs = dataset_sequences(p.file);
    for (size_t e = 0; e < seqs.size(); ++e)
      if (!fs::exists(fs::path(p.out) / seqs[e].split / seqs[e].folder / "poses.txt")) {
        done[e % p.shards] = false;
        out[e % p.shards].items.push_back(seqs[e].split + "/" + seqs[e].folder);
      }
  } else {
    auto suite = scenarios::load_suite(p.file);
    if (const auto seeds = seeds_in(p.args)) suite.seeds = *seeds;
    for (size_t i = 0; i < p.shards; ++i) done[i] = fs::exists(p.shard_dir(i) / "suite.json");
    for (const auto& j : harness::expand_suite(suite)) {
      const size_t i = j.index % p.shards;
      if (!done[i] && !fs::exists(p.shard_dir(i) / "jobs" / j.id / "results.json")) out[i].items.push_back(j.id);
    }
  }
  std::vector<Missing> missing;
  for (size_t i = 0; i < p.shards; ++i)
    if (!done[i]) missing.push_back(out[i]);
  return missing;
}

std::string shard_job(const Plan& p, size_t i) {
  for (auto s = p.submissions.rbegin(); s != p.submissions.rend(); ++s)
    if (std::find(s->shards.begin(), s->shards.end(), i) != s->shards.end()) return s->array_job + "_" + std::to_string(i);
  return "";
}

namespace {

int run_verb(std::vector<std::string> args) {  // a verb of ours, in this process
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  const std::string verb = args.front();
  if (verb == "sweep") return cmd_sweep(static_cast<int>(argv.size()), argv.data());
  return cmd_dataset(static_cast<int>(argv.size()), argv.data());
}

}  // namespace

int merge(const fs::path& out_dir) {
  const Plan p = read_plan(out_dir);
  const auto missing = missing_shards(p);
  for (const auto& m : missing) {
    const std::string job = shard_job(p, m.shard);
    fmt::print(stderr, "storm slurm: shard {} of {} (Slurm job {}) did not finish: {} without results: {}\n", m.shard,
               p.shards, job.empty() ? "never submitted" : job, m.items.size(),
               fmt::join(m.items, ", "));
  }
  if (!missing.empty()) {
    fmt::print(stderr, "storm slurm: {} of {} shards missing (their logs: {}); resubmit them: storm slurm --resume {}\n",
               missing.size(), p.shards, (p.slurm_dir() / "logs").string(), p.out);
    return 1;
  }
  if (p.verb == "dataset") {  // every sequence is there: the one-machine run keeps them all, writes the rest
    std::vector<std::string> args = {"dataset", p.file, "--quiet", "--out", p.out};
    args.insert(args.end(), p.args.begin(), p.args.end());
    return run_verb(args);
  }
  std::vector<fs::path> dirs;
  for (size_t i = 0; i < p.shards; ++i) dirs.push_back(p.shard_dir(i));
  const harness::SuiteOutcome s = harness::merge_suites(dirs, p.out);
  if (p.verb == "suite") {
    harness::print_summary(stdout, s);
    return suite_exit(s);
  }
  // A sweep: its tables from the joined jobs (all kept: nothing runs again).
  std::vector<std::string> args = {"sweep", p.file, "--resume", "--quiet", "--out", p.out};
  args.insert(args.end(), p.args.begin(), p.args.end());
  return run_verb(args);
}

}  // namespace storm::cli::slurm
