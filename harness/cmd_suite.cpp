// storm suite / storm merge / storm sweep: many jobs, criteria, shards, the paper's tables.
#include <algorithm>
#include <filesystem>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "harness/cli.hpp"
#include "harness/fidelity.hpp"
#include "harness/report.hpp"
#include "harness/report_sections.hpp"
#include "harness/results.hpp"
#include "harness/suite.hpp"
#include "harness/suite_flags.hpp"
#include "scenarios/loader.hpp"

namespace storm::harness {

namespace fs = std::filesystem;

namespace {

/// 2 when a job's scenario does not build (bad input, as for storm run), else 1 when a job failed.
int suite_exit(const SuiteOutcome& s) {
  if (s.bad_input()) {
    fmt::print(stderr, "{} of {} jobs have a scenario that does not build (storm scenario check names them)\n",
               s.bad_input(), s.jobs.size());
    return 2;
  }
  return s.failed() ? 1 : 0;
}

}  // namespace

size_t jobs_flag(const cxxopts::ParseResult& r) {
  if (!r.count("jobs")) return 1;
  const int n = r["jobs"].as<int>();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (n < 1 || n > 256)
    throw UsageError(fmt::format("--jobs {}: allowed 1 .. 256 (this machine has {} cores)", n, cores));
  return static_cast<size_t>(n);
}

SuiteOptions suite_options(const cxxopts::ParseResult& r) {
  SuiteOptions o;
  if (r.count("out")) o.out = r["out"].as<std::string>();
  o.jobs = jobs_flag(r);
  if (r.count("shard")) o.shard = parse_shard(r["shard"].as<std::string>());
  o.resume = r.count("resume") > 0;
  if (o.resume && o.out.empty()) throw UsageError("--resume needs --out (the folder of the interrupted run)");
  o.quiet = r.count("quiet") > 0;
  if (r.count("detector-config")) o.detector_config = r["detector-config"].as<std::string>();
  if (r.count("exec-timeout")) o.exec_timeout = exec_timeout_flag(r["exec-timeout"].as<double>());
  if (r.count("seconds")) {
    o.seconds = seconds_flag(r["seconds"].as<double>());
  }
  return o;
}

void add_suite_flags(cxxopts::OptionAdder& add) {
  add("out", "folder for jobs/<id>/results.json + frames.csv, suite.json, junit.xml",
      cxxopts::value<std::string>());
  add("jobs", "jobs run in parallel on local cores (default 1)", cxxopts::value<int>());
  add("shard", "run only shard I of N (0 <= I < N): jobs j with j mod N = I", cxxopts::value<std::string>());
  add("resume", "keep the jobs of --out that finished (their results.json exists), run the rest");
  add("seconds", "cut every scenario to this many seconds", cxxopts::value<double>());
  add("detector-config", "YAML overrides of the detectors' configurations", cxxopts::value<std::string>());
  add("exec-timeout", "s an exec: detector may take per frame (default 10)", cxxopts::value<double>());
  add("quiet", "no progress bar");
  add("h,help", "show this help");
}

int cmd_suite(int argc, char** argv) {
  cxxopts::Options opts(
      "storm suite",
      "Run a suite (../shared/SCENARIOS.md): every job x seed with the suite's detectors on identical\n"
      "scans, check each criterion, print expected and actual values, write JUnit XML and JSON.\n"
      "Exit 0 when every criterion passes, 1 when one fails, 2 on bad input.\n\n"
      "examples:\n  storm suite scenarios/suites/ci.yaml --jobs 2 --out out/ci\n"
      "  storm suite scenarios/suites/paper.yaml --shard $SLURM_ARRAY_TASK_ID/8 --out "
      "out/paper-$SLURM_ARRAY_TASK_ID\n"
      "  storm merge out/paper-* --out out/paper\n");
  auto add = opts.add_options();
  add_suite_flags(add);
  add("seeds", "comma-separated seeds instead of the suite's", cxxopts::value<std::string>());
  add("suite", "suite file", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"suite"});
  opts.positional_help("SUITE.yaml");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  if (!r.count("suite") || r["suite"].as<std::vector<std::string>>().size() != 1)
    throw UsageError("name one suite file");
  const SuiteOptions o = suite_options(r);
  auto suite = scenarios::load_suite(r["suite"].as<std::vector<std::string>>().front());
  if (r.count("seeds")) suite.seeds = seeds_flag(r["seeds"].as<std::string>());
  const SuiteOutcome s = run_suite(suite, o);
  print_summary(stdout, s);
  if (!o.out.empty()) fmt::print("written: {0}/suite.json, {0}/junit.xml, {0}/jobs/\n", o.out.string());
  return suite_exit(s);
}

int cmd_merge(int argc, char** argv) {
  cxxopts::Options opts(
      "storm merge",
      "Join the output folders of a suite's shards into one result set (jobs/, suite.json,\n"
      "junit.xml). Exit 1 when a criterion failed, 2 on bad input (folders of different\n"
      "suites, a job in two shards).\n\nexample:\n  storm merge out/ci-0 out/ci-1 --out out/ci\n");
  auto add = opts.add_options();
  add("out", "merged folder", cxxopts::value<std::string>());
  add("h,help", "show this help");
  add("dirs", "shard folders", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"dirs"});
  opts.positional_help("DIR...");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  if (!r.count("out")) throw UsageError("--out DIR is required");
  if (!r.count("dirs")) throw UsageError("name the shard folders to merge");
  std::vector<fs::path> dirs;
  for (const auto& d : r["dirs"].as<std::vector<std::string>>()) dirs.emplace_back(d);
  const SuiteOutcome s = merge_suites(dirs, r["out"].as<std::string>());
  print_summary(stdout, s);
  if (s.jobs.size() != s.total_jobs)
    fmt::print("note: {} of the suite's {} jobs are here: a shard is missing\n", s.jobs.size(), s.total_jobs);
  return suite_exit(s);
}

namespace {

// The worst episodes of the sweep drawn by storm view into out/views/<episode>/, where storm
// report finds them (report_sections.hpp).
void draw_worst_episodes(const fs::path& out, size_t n) {
  // The sweep's results as storm report will read them, so that the episodes carry their inputs.
  std::vector<RunResult> runs;
  std::vector<std::string> files;
  for (const auto& f : find_results({(out / "jobs").string()})) {
    runs.push_back(read_results(f));
    files.push_back(f.string());
  }
  const ReportData with_inputs = collect_report(runs, files);
  size_t drawn = 0;
  for (const auto& e : with_inputs.episodes) {
    if (drawn == n) break;
    if (e.scenario_file.empty()) continue;
    const std::string dir = (out / "views" / report::episode_folder(e)).string();
    const uint64_t a = e.episode.first > 10 ? e.episode.first - 10 : 0;
    std::vector<std::string> args = {"view", e.scenario_file, "--detector", e.method, "--frames",
                                     fmt::format("{}-{}", a, e.episode.last + 10), "--png-every", "5", "--out", dir};
    if (e.seed) args.insert(args.end(), {"--seed", std::to_string(*e.seed)});
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    fmt::print("episode {} of {}: {} {} {} frames {}-{} ({})\n", drawn + 1, n, e.method, e.job, e.episode.what,
               e.episode.first, e.episode.last, e.episode.cause);
    cmd_view(static_cast<int>(argv.size()), argv.data());
    ++drawn;
  }
}

}  // namespace

std::vector<RunResult> finished_runs(const SuiteOutcome& s, int& exit_code) {
  size_t errors = 0;
  for (const auto& jo : s.jobs)
    if (!jo.error.empty()) fmt::print(stderr, "error: job {}: {}\n", jo.job.id, jo.error), ++errors;
  if (errors) {
    fmt::print(stderr, "{} of {} jobs did not finish: no tables\n", errors, s.jobs.size());
    exit_code = s.bad_input() ? 2 : 1;
    return {};
  }
  std::vector<RunResult> runs;
  for (const auto& jo : s.jobs) runs.push_back(jo.result);
  return runs;
}

std::vector<uint64_t> seeds_flag(const std::string& s) {
  std::vector<uint64_t> out;
  for (const auto& v : split_list(s)) {
    if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v.size() > 18)
      throw UsageError(fmt::format("--seeds {}: '{}' is not a seed (a whole number >= 0)", s, v));
    out.push_back(std::stoull(v));
  }
  return out;
}

int cmd_sweep(int argc, char** argv) {
  cxxopts::Options opts(
      "storm sweep",
      "The paper's experiments: people among 4-31 obstacles and a quadcopter among 0-26 (the\n"
      "suite scenarios/suites/paper.yaml, or another), over several seeds; prints Tables I and II\n"
      "per method and clutter level (counts summed over the seeds) and the runtime table in the\n"
      "layout of Table III.\n\n"
      "examples:\n  storm sweep --seeds 1,2,3 --jobs 2 --out out/sweep\n  storm sweep --seeds 1 --seconds "
      "20\n");
  auto add = opts.add_options();
  add_suite_flags(add);
  add("seeds", "comma-separated seeds (default: the suite's)", cxxopts::value<std::string>());
  add("detector", "detectors, comma separated, or all (default: the suite's)", cxxopts::value<std::string>());
  add("suite", "suite file (default scenarios/suites/paper.yaml)",
      cxxopts::value<std::vector<std::string>>());
  add("views", "draw the N worst episodes (storm view) into --out/views for the report", cxxopts::value<int>());
  opts.parse_positional({"suite"});
  opts.positional_help("[SUITE.yaml]");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  SuiteOptions o = suite_options(r);
  const std::string file = r.count("suite") ? r["suite"].as<std::vector<std::string>>().front()
                                            : data_path("scenarios/suites/paper.yaml");
  auto suite = scenarios::load_suite(file);
  if (r.count("seeds")) suite.seeds = seeds_flag(r["seeds"].as<std::string>());
  if (r.count("detector")) {
    const auto specs = detector_specs(r["detector"].as<std::string>(), SpecOptions{o.detector_config, {}, o.exec_timeout});
    o.exec_base = fs::current_path();  // exec: paths on the command line are from the working folder
    suite.detectors.clear();
    for (const auto& sp : specs) suite.detectors.push_back(sp.name);
  }
  for (auto& j : suite.jobs)  // criteria of detectors not run are dropped: a sweep reports, it does not gate
    j.criteria.erase(std::remove_if(j.criteria.begin(), j.criteria.end(),
                                    [&](const scenarios::Criterion& c) {
                                      return std::find(suite.detectors.begin(), suite.detectors.end(),
                                                       c.detector) == suite.detectors.end();
                                    }),
                     j.criteria.end());
  const SuiteOutcome s = run_suite(suite, o);
  int code = 0;
  const std::vector<RunResult> runs = finished_runs(s, code);
  if (code) return code;
  // One clutter level per scenario file, counts summed over the seeds (harness/report.hpp).
  const ReportData data = collect_report(runs);
  int table = 0;
  for (size_t i = 0; i < data.levels.size();) {
    const std::string actors = data.levels[i].actors;
    ++table;
    fmt::print("\nTable {}: {} among static obstacles (counts summed over seeds)\n",
               table == 1 ? "I" : table == 2 ? "II" : std::to_string(table), actors);
    for (; i < data.levels.size() && data.levels[i].actors == actors; ++i) {
      const LevelResult& l = data.levels[i];
      std::string seeds;
      for (const auto sd : l.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(sd);
      fmt::print("\n# Obs {}  ({}, seeds {})\n", l.obstacles, l.scenario, seeds);
      std::vector<std::string> names;
      std::vector<std::array<Metrics, 3>> m;
      for (const auto& d : data.methods) {
        const auto it = l.counts.find(d);
        if (it == l.counts.end()) continue;
        names.push_back(d);
        std::array<Metrics, 3> row;
        for (size_t t = 0; t < 3; ++t) row[t] = metrics(it->second[static_cast<size_t>(kTableIdx[t])]);
        m.push_back(row);
      }
      print_table(stdout, names, m);
    }
  }
  fmt::print("\nTable III: runtime, ms per scan (mean over all jobs, this machine, one thread per job)\n");
  fmt::print("{:<10} {:>11} {:>8} {:>11} {:>8} {:>8}\n", "Method", "Pre-process", "MOS", "Clustering",
             "Fusion", "Total");
  for (const auto& d : data.methods) {
    const StageMeans& t = data.times.at(d);
    fmt::print("{:<10} {:>11.2f} {:>8.2f} {:>11.2f} {:>8.2f} {:>8.2f}\n", d, t.preprocess, t.mos, t.clustering,
               t.fusion, t.total);
    if (t.gridnet > 0)
      fmt::print(
          "{:<10} {:>11} {:>8.2f} {:>11} {:>8} {:>8.2f}  (GridNet, in its own thread beside the OGM "
          "pipeline)\n",
          "  GridNet", "-", t.gridnet, "-", "-", t.gridnet);
  }
  // Beside the paper's values, where the levels are the paper's.
  try {
    const Fidelity f = compute_fidelity(data, read_paper_tables(paper_tables_file()));
    if (!f.merit.empty()) {
      fmt::print("\n");
      print_fidelity(stdout, f, FidelityBounds{});
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "note: no comparison with the paper: {}\n", e.what());
  }
  if (!o.out.empty()) {
    const int views = r.count("views") ? r["views"].as<int>() : 0;
    if (views > 0) draw_worst_episodes(o.out, static_cast<size_t>(views));
    fmt::print("\nwritten: {0}/suite.json, {0}/junit.xml, {0}/jobs/ (storm report {0} --out DIR makes the report)\n",
               o.out.string());
  }
  return 0;
}

}  // namespace storm::harness
