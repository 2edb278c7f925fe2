// storm slurm: a suite, a sweep or GridNet's dataset as a Slurm job array of shards and a merge job
// that depends on it (afterany); --resume resubmits only what is missing; --merge is the merge job.
#include <array>
#include <cstdio>
#include <sys/wait.h>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/dataset.hpp"
#include "cli/options.hpp"
#include "cli/slurm.hpp"
#include "common/atomic_file.hpp"
#include "common/data_path.hpp"
#include "harness/errors.hpp"
#include "harness/suite.hpp"
#include "scenarios/loader.hpp"

namespace storm::cli {

namespace fs = std::filesystem;
using harness::InputError;
using harness::UsageError;

namespace {

VerbOptions slurm_verb_options() {
  VerbOptions opts(
      "storm slurm",
      "Run a suite, a sweep or GridNet's dataset on a Slurm cluster: writes OUT/slurm/shards.sbatch (a\n"
      "job array, one task per shard: storm VERB --shard I/N) and OUT/slurm/merge.sbatch (joins the\n"
      "shards as one machine would, after the array ends however it ends: afterany), submits both\n"
      "with sbatch and prints their job ids. Arguments after -- go to every shard's verb. The merge\n"
      "job names the shards and jobs left without results and exits 1; --resume OUT resubmits only\n"
      "those. OUT must be on a filesystem every node sees, and storm at the same path on every node.\n"
      "VERB: suite (default), sweep or dataset.\n\n"
      "examples:\n"
      "  storm slurm scenarios/suites/paper.yaml --shards 8 --out /shared/paper\n"
      "  storm slurm sweep --shards 8 --cpus-per-task 2 --out /shared/sweep -- --seeds 1,2,3\n"
      "  storm slurm dataset models/recipe.yaml --shards 20 --cpus-per-task 1 --out /shared/gridnet\n"
      "  storm slurm --resume /shared/paper          # after a shard failed or was cancelled\n"
      "  storm slurm scenarios/suites/ci.yaml --shards 3 --out out/ci --dry-run\n");
  auto add = opts.add();
  add("shards", "shards: array tasks (each runs the jobs j with j mod N = I)", cxxopts::value<size_t>());
  add("out", "results folder, on a shared filesystem", cxxopts::value<std::string>());
  add("cpus-per-task", "CPUs per shard; its storm runs as many jobs at a time (--jobs)",
      cxxopts::value<size_t>()->default_value("2"));
  add("partition", "Slurm partition (default: the cluster's)", cxxopts::value<std::string>());
  add("time", "time limit per shard, as sbatch --time (e.g. 2:00:00)", cxxopts::value<std::string>());
  add("sbatch-arg", "one more #SBATCH line for both scripts (repeatable), e.g. --sbatch-arg=--mem=4G",
      cxxopts::value<std::vector<std::string>>());
  add("dry-run", "print the scripts, write and submit nothing");
  add("resume", "resubmit the shards of this folder that did not finish, and a merge job", cxxopts::value<std::string>());
  add("merge", "the merge job's work on this folder (exit 1 naming what is missing)", cxxopts::value<std::string>());
  add("what", "[suite|sweep|dataset] FILE", cxxopts::value<std::vector<std::string>>());
  opts.positional("what", "[VERB] FILE");
  return opts;
}

// Runs a command, returns its stdout; InputError-free: a failing sbatch is the cluster's answer.
std::string run_capture(const std::string& cmd, int& status) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) throw std::runtime_error("cannot start: " + cmd);
  std::array<char, 4096> buf{};
  while (const size_t n = fread(buf.data(), 1, buf.size(), f)) out.append(buf.data(), n);
  const int rc = pclose(f);
  status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
  return out;
}

std::string sbatch(const std::vector<std::string>& args) {
  std::string cmd = "sbatch --parsable";
  for (const auto& a : args) cmd += " '" + a + "'";
  int status = 0;
  std::string out = run_capture(cmd, status);  // its stderr (warnings, errors) goes to ours
  if (status == 127)
    throw std::runtime_error("sbatch not found on PATH: storm slurm submits with Slurm's sbatch (--dry-run "
                             "prints the scripts without it)");
  if (status != 0) throw std::runtime_error(fmt::format("{} failed (exit {}): {}", cmd, status, out));
  const std::string id = out.substr(0, out.find_first_of(";\n"));  // "<id>" or "<id>;<cluster>"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error(fmt::format("{} printed '{}', not a job id", cmd, out));
  return id;
}

// Submits the array for `shards` (all: no --array override) and the merge job after it.
void submit(slurm::Plan& p, const std::vector<size_t>& shards) {
  slurm::Submission s;
  s.shards = shards;
  if (!shards.empty()) {
    std::vector<std::string> args;
    if (shards.size() != p.shards) args.push_back("--array=" + fmt::format("{}", fmt::join(shards, ",")));
    args.push_back((p.slurm_dir() / "shards.sbatch").string());
    s.array_job = sbatch(args);
  }
  std::vector<std::string> args;
  if (!s.array_job.empty()) args.push_back("--dependency=afterany:" + s.array_job);
  args.push_back((p.slurm_dir() / "merge.sbatch").string());
  s.merge_job = sbatch(args);
  p.submissions.push_back(s);
  slurm::write_plan(p);
  if (!s.array_job.empty())
    fmt::print("submitted: job array {} ({} of {} shards: {}), merge job {} (afterany:{})\n", s.array_job, shards.size(),
               p.shards, fmt::join(shards, ","), s.merge_job, s.array_job);
  else
    fmt::print("submitted: merge job {} (every shard had finished)\n", s.merge_job);
  fmt::print("follow: squeue -j {}{}   logs: {}/logs/\n", s.array_job.empty() ? "" : s.array_job + ",", s.merge_job,
             p.slurm_dir().string());
  fmt::print("results: {} once job {} ends (its log names any shard left without results; then: storm slurm "
             "--resume {})\n",
             p.out, s.merge_job, p.out);
}

slurm::Plan plan_from(const cxxopts::ParseResult& r, const std::vector<std::string>& verb_args) {
  slurm::Plan p;
  auto what = positionals(r, "what");
  p.verb = "suite";
  if (!what.empty() && (what[0] == "suite" || what[0] == "sweep" || what[0] == "dataset")) {
    p.verb = what[0];
    what.erase(what.begin());
  }
  if (what.size() > 1) throw UsageError(fmt::format("one {} file, not {}", p.verb, what.size()));
  if (what.empty() && p.verb != "sweep") throw UsageError(fmt::format("name the {} file", p.verb == "dataset" ? "recipe" : "suite"));
  p.file = fs::absolute(what.empty() ? common::data_path("scenarios/suites/paper.yaml") : what[0]).lexically_normal().string();
  if (!fs::exists(p.file)) throw InputError(fmt::format("{}: no such file", p.file));
  if (!r.count("shards") || r["shards"].as<size_t>() < 1) throw UsageError("--shards N (N >= 1) is required");
  if (!r.count("out")) throw UsageError("--out DIR is required (on a filesystem every node sees)");
  p.shards = r["shards"].as<size_t>();
  p.cpus_per_task = r["cpus-per-task"].as<size_t>();
  if (p.cpus_per_task < 1) throw UsageError("--cpus-per-task must be at least 1");
  if (r.count("partition")) p.partition = r["partition"].as<std::string>();
  if (r.count("time")) p.time = r["time"].as<std::string>();
  if (r.count("sbatch-arg")) p.sbatch_args = r["sbatch-arg"].as<std::vector<std::string>>();
  for (const auto& a : verb_args)
    for (const char* own : {"--shard", "--out", "--resume", "--jobs"})
      if (a == own || a.rfind(std::string(own) + "=", 0) == 0)
        throw UsageError(fmt::format("{} after --: storm slurm sets it for every shard (--cpus-per-task sets --jobs)", own));
  p.args = verb_args;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  p.storm = ec ? "storm" : self.string();
  p.workdir = fs::current_path().string();
  p.out = fs::absolute(r["out"].as<std::string>()).lexically_normal().string();
  if (p.verb == "dataset") cli::dataset_sequences(p.file);  // a bad recipe fails here, not on the nodes
  else scenarios::load_suite(p.file);
  return p;
}

}  // namespace

int cmd_slurm(int argc, char** argv) {
  // Everything after "--" belongs to the shards' verb.
  std::vector<std::string> verb_args;
  int own = argc;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      own = i;
      for (int k = i + 1; k < argc; ++k) verb_args.emplace_back(argv[k]);
      break;
    }
  VerbOptions opts = slurm_verb_options();
  const auto parsed = opts.parse(own, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (r.count("merge")) return slurm::merge(r["merge"].as<std::string>());
  if (r.count("resume")) {
    slurm::Plan p = slurm::read_plan(r["resume"].as<std::string>());
    std::vector<size_t> shards;
    for (const auto& m : slurm::missing_shards(p)) shards.push_back(m.shard);
    if (shards.empty()) fmt::print("every shard of {} finished\n", p.out);
    submit(p, shards);
    return 0;
  }
  slurm::Plan p = plan_from(r, verb_args);
  if (r.count("dry-run")) {
    fmt::print("# {}/shards.sbatch\n{}\n# {}/merge.sbatch\n{}", p.slurm_dir().string(), slurm::shards_script(p),
               p.slurm_dir().string(), slurm::merge_script(p));
    fmt::print("# submitted as: sbatch --parsable shards.sbatch; sbatch --parsable --dependency=afterany:<its id> "
               "merge.sbatch\n");
    return 0;
  }
  if (fs::exists(p.slurm_dir() / "plan.json"))
    throw InputError(fmt::format("{}: already holds a submitted run (storm slurm --resume {} continues it)", p.out, p.out));
  common::ensure_writable_dir(p.slurm_dir() / "logs");
  common::write_file_atomic(p.slurm_dir() / "shards.sbatch", slurm::shards_script(p));
  common::write_file_atomic(p.slurm_dir() / "merge.sbatch", slurm::merge_script(p));
  slurm::write_plan(p);
  std::vector<size_t> all(p.shards);
  for (size_t i = 0; i < p.shards; ++i) all[i] = i;
  submit(p, all);
  return 0;
}

}  // namespace storm::cli
