// storm sweep: the paper's experiments over seeds, Tables I, II and III, the worst episodes drawn.
#include <filesystem>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "cli/suite_flags.hpp"
#include "harness/results.hpp"
#include "harness/suite.hpp"
#include "reports/fidelity.hpp"
#include "reports/report.hpp"
#include "reports/report_sections.hpp"
#include "scenarios/loader.hpp"

namespace storm::cli {

using namespace harness;
using namespace reports;
namespace fs = std::filesystem;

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

// Tables I and II: one per actor group, one per clutter level, counts summed over the seeds.
void print_level_tables(const ReportData& data) {
  int table = 0;
  for (size_t i = 0; i < data.levels.size();) {
    const std::string actors = data.levels[i].actors;
    ++table;
    fmt::print("\nTable {}: {} among static obstacles (counts summed over seeds)\n",
               table == 1 ? "I" : table == 2 ? "II" : std::to_string(table), actors);
    for (; i < data.levels.size() && data.levels[i].actors == actors; ++i) {
      const LevelResult& l = data.levels[i];
      fmt::print("\n# Obs {}  ({}, seeds {})\n", l.obstacles, l.scenario, seeds_text(l));
      const LevelTable t = level_table(data, l);
      print_table(stdout, t.names, t.rows);
    }
  }
}

// Table III's layout: mean ms per scan by stage.
void print_runtime(const ReportData& data) {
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
}

}  // namespace

// storm sweep's options and help.
static VerbOptions sweep_verb_options() {
  VerbOptions opts(
      "storm sweep",
      "The paper's experiments: people among 4-31 obstacles and a quadcopter among 0-26 (the\n"
      "suite scenarios/suites/paper.yaml, or another), over several seeds; prints Tables I and II\n"
      "per method and clutter level (counts summed over the seeds) and the runtime table in the\n"
      "layout of Table III.\n\n"
      "examples:\n  storm sweep --seeds 1,2,3 --jobs 2 --out out/sweep\n  storm sweep --seeds 1 --seconds "
      "20\n");
  auto add = opts.add();
  add_suite_flags(add);
  add("seeds", "comma-separated seeds (default: the suite's)", cxxopts::value<std::string>());
  add("detector", "detectors, comma separated, or all (default: the suite's)", cxxopts::value<std::string>());
  add("suite", "suite file (default scenarios/suites/paper.yaml)",
      cxxopts::value<std::vector<std::string>>());
  add("views", "draw the N worst episodes (storm view) into --out/views for the report", cxxopts::value<int>());
  opts.positional("suite", "[SUITE.yaml]");
  return opts;
}

int cmd_sweep(int argc, char** argv) {
  VerbOptions opts = sweep_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  SuiteOptions o = suite_options(r);
  const std::string file = r.count("suite") ? r["suite"].as<std::vector<std::string>>().front()
                                            : common::data_path("scenarios/suites/paper.yaml");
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
  // One clutter level per scenario file, counts summed over the seeds (reports/report.hpp).
  const ReportData data = collect_report(runs);
  print_level_tables(data);
  print_runtime(data);
  // Beside the paper's values, where the levels are the paper's.
  try {
    const Fidelity f = compute_fidelity(data, read_paper_tables(paper_tables_file()));
    if (!f.merit.empty()) {
      fmt::print("\n");
      print_fidelity(stdout, f, calibration_bounds());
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

}  // namespace storm::cli
