// storm run / storm demo / storm replay: one job (one source, the chosen detectors on identical
// frames), scored, printed in the paper's Table I layout, optionally written as results.json +
// frames.csv.
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "harness/cli.hpp"
#include "harness/progress.hpp"
#include "harness/results.hpp"
#include "harness/run.hpp"

namespace storm::harness {

namespace {

void add_common(cxxopts::OptionAdder& add, const std::string& default_detectors) {
  add(
      "detector",
      "detectors, comma separated, or all (" +
          [] {
            std::string s;
            for (const auto& n : detector::available_detectors()) s += (s.empty() ? "" : ", ") + n;
            return s;
          }() +
          ", or exec:PATH[:ARGS], an external program: harness/README.md)",
      cxxopts::value<std::string>()->default_value(default_detectors));
  add("detector-config", "YAML overrides of the detectors' configurations (detector/README.md)",
      cxxopts::value<std::string>());
  add("exec-timeout", "s an exec:PATH[:ARGS] detector may take per frame (default 10)",
      cxxopts::value<double>());
  add("burn-in", "s at the start left out of the scores (default: the scenario's, 2 for the demo)",
      cxxopts::value<double>());
  add("out", "write results.json and frames.csv into this folder", cxxopts::value<std::string>());
  add("per-scan", "print one line per scan");
  add("breakdown", "print recall by kind, speed, visibility and proximity");
  add("scoring", "the table's scoring: paper (markers, ground plane, harness/README.md) or strict (box centres, 3D)",
      cxxopts::value<std::string>()->default_value("paper"));
  add("quiet", "only the table (no progress bar, no per-scan lines)");
  add("h,help", "show this help");
}

/// Runs the job and prints what the flags ask; returns the exit code.
int run_and_report(FrameSource& src, SourceInfo info, const cxxopts::ParseResult& r,
                   const std::string& verb, std::vector<DetectorSpec> recorded = {}) {
  if (r.count("burn-in")) info.burn_in = r["burn-in"].as<double>();
  Scoring scoring = Scoring::paper;
  try {
    scoring = parse_scoring(r["scoring"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--scoring {}", e.what()));
  }
  if (!(info.burn_in >= 0 && info.burn_in < info.duration))
    throw UsageError(
        fmt::format("--burn-in {}: allowed 0 <= burn-in < the run's {:.6g} s", info.burn_in, info.duration));
  SpecOptions so;
  if (r.count("detector-config")) so.config_file = r["detector-config"].as<std::string>();
  if (r.count("exec-timeout")) so.exec_timeout = exec_timeout_flag(r["exec-timeout"].as<double>());
  std::vector<DetectorSpec> specs;
  if (!r["detector"].as<std::string>().empty()) specs = detector_specs(r["detector"].as<std::string>(), so);
  for (auto& s : recorded) {
    for (const auto& b : specs)
      if (b.name == s.name)
        throw UsageError(fmt::format("--name {}: also a --detector; give the recorded detections another name",
                                     s.name));
    specs.push_back(std::move(s));
  }
  const bool quiet = r.count("quiet") > 0;
  std::optional<std::string> out;
  if (r.count("out")) out = r["out"].as<std::string>();
  RunOptions opt;
  Progress bar(fmt::format("{} {}", verb, info.name), src.frames(), !quiet && !r.count("per-scan"));
  opt.progress = [&](uint64_t, uint64_t) { bar.advance(); };
  if (r.count("per-scan") && !quiet) {
    fmt::print("{:>5} {:>9} {:>7} {:>9} {:>7}", "frame", "stamp[s]", "points", "on-actors", "sim ms");
    for (const auto& s : specs) fmt::print(" {:>16}", s.name + " tracks/ms");
    fmt::print("\n");
    opt.on_frame = [](const FrameReport& f) {
      fmt::print("{:>5} {:>9.6f} {:>7} {:>9} {:>7.2f}", f.frame, f.stamp, f.points, f.truth_returns,
                 f.sim_ms);
      for (size_t d = 0; d < f.tracks.size(); ++d) fmt::print(" {:>9} {:>6.2f}", f.tracks[d], f.ms[d]);
      fmt::print("{}\n", f.scored ? "" : "  (burn-in)");
    };
  }
  const RunResult res = run_job(src, info, specs, opt);
  bar.finish();
  for (const auto& s : specs)
    if (s.recorded && s.recorded->unused_rows())
      fmt::print(stderr, "warning: {}: {} of {} detections have a stamp within {} s of no frame's stamp\n",
                 s.recorded->file, s.recorded->unused_rows(), s.recorded->rows, s.stamp_tolerance);
  if (out) write_results(*out, res);
  fmt::print("{}{}: {} scans ({:.1f} s), {} scored after {:.1f} s of burn-in; {} {:.2f} ms per scan",
             quiet ? "" : "\n", info.name, res.frames, info.duration, res.scored_frames, info.burn_in,
             info.seed ? "simulation" : "reading", res.sim_ms);
  for (const auto& d : res.detectors) fmt::print(", {} {:.2f} ms", d.name, d.ms_total);
  fmt::print("\n");
  for (const auto& d : res.detectors)
    if (d.warnings.rejected_frames || d.warnings.dropped_points)
      fmt::print("warning: {}: {} frames rejected, {} points dropped (last: {})\n", d.name,
                 d.warnings.rejected_frames, d.warnings.dropped_points, d.warnings.last);
  if (!res.has_truth) {
    fmt::print("no ground truth (no truth.csv): nothing scored{}\n",
               out ? "; tracks per frame are in " + *out + "/frames.csv" : "");
    return 0;
  }
  fmt::print("\n");
  print_table(stdout, res, scoring);
  if (r.count("breakdown")) {
    fmt::print("\n");
    print_breakdown(stdout, res);
  }
  if (res.detectors.size() > 1) fmt::print("(* best in its column)\n");
  fmt::print("{}\n", scoring_note(scoring));
  if (out) fmt::print("results: {}/results.json, per frame: {}/frames.csv\n", *out, *out);
  return 0;
}

std::optional<uint64_t> seed_of(const cxxopts::ParseResult& r) {
  if (r.count("seed")) return r["seed"].as<uint64_t>();
  return std::nullopt;
}

}  // namespace

int cmd_run(int argc, char** argv) {
  cxxopts::Options opts(
      "storm run",
      "Simulate a scenario once, feed the identical scans to each chosen detector (a\n"
      "paired comparison), score them against the exact ground truth and print the\n"
      "paper's Table I layout; --out writes results.json and frames.csv\n"
      "(schema in harness/README.md).\n\n"
      "examples:\n  storm run scenarios/paper/humans_16.yaml\n"
      "  storm run scenarios/paper/quad_26.yaml --detector storm-ng,dynablox --out out/q26\n");
  auto add = opts.add_options();
  add_common(add, "all");
  add("seconds", "simulated time, s (default: the scenario's duration)", cxxopts::value<double>());
  add("seed", "replace the scenario's seed", cxxopts::value<uint64_t>());
  add("scenario", "scenario file", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"scenario"});
  opts.positional_help("SCENARIO");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  if (!r.count("scenario") || r["scenario"].as<std::vector<std::string>>().size() != 1)
    throw UsageError("name one scenario file (storm demo runs the built-in one)");
  SourceInfo info;
  auto src = simulated_source(r["scenario"].as<std::vector<std::string>>().front(), seed_of(r),
                              r.count("seconds") ? seconds_flag(r["seconds"].as<double>()) : 0.0, info);
  return run_and_report(*src, info, r, "run");
}

int cmd_demo(int argc, char** argv) {
  cxxopts::Options opts(
      "storm demo",
      "The built-in demo: simulate the demo room (a closed room, a table, a pillar, boxes and\n"
      "one moving box) or a scenario file, feed the identical scans to every available detector,\n"
      "and score them against the exact ground truth in the layout of the paper's Table I\n"
      "(storm run on a built-in scenario).\n\n"
      "examples:\n  storm demo --seconds 5\n  storm demo --scenario scenarios/paper/humans_16.yaml --seconds "
      "30 --quiet\n");
  auto add = opts.add_options();
  add_common(add, "all");
  add("scenario", "a scenario file instead of the demo room", cxxopts::value<std::string>());
  add("seconds", "simulated time, s (default: 5, or the scenario's duration)", cxxopts::value<double>());
  add("seed", "seed of all randomness (default: 1, or the scenario's)", cxxopts::value<uint64_t>());
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  SourceInfo info;
  auto src = simulated_source(r.count("scenario") ? r["scenario"].as<std::string>() : "", seed_of(r),
                              r.count("seconds") ? seconds_flag(r["seconds"].as<double>()) : 0.0, info);
  return run_and_report(*src, info, r, "demo");
}

int cmd_replay(int argc, char** argv) {
  cxxopts::Options opts(
      "storm replay",
      "Run detectors on a recorded sequence, real or simulated: a SemanticKITTI-style folder\n"
      "(velodyne/*.bin, poses.txt, times.txt, optional odometry.csv for the body velocity) or a\n"
      "folder of PCD files with odometry.csv or poses.csv (columns stamp,x,y,z,qw,qx,qy,qz[,vx_body,\n"
      "vy_body,vz_body]). With a truth.csv (sim/README.md) it scores; otherwise --out gets the tracks\n"
      "per frame.\n\n"
      "examples:\n  storm simulate scenarios/ci/human_04_short.yaml --out out/rec\n"
      "  storm replay out/rec --detector storm-ng\n");
  auto add = opts.add_options();
  add_common(add, "storm-ng");
  add("dir", "recording folder", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"dir"});
  opts.positional_help("DIR");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  if (!r.count("dir") || r["dir"].as<std::vector<std::string>>().size() != 1)
    throw UsageError("name one recording folder");
  SourceInfo info;
  auto src = recorded_source(r["dir"].as<std::vector<std::string>>().front(), info);
  return run_and_report(*src, info, r, "replay");
}

int cmd_score(int argc, char** argv) {
  cxxopts::Options opts(
      "storm score",
      "Score detections that your system produced offline (for example from a ROS bag of simulated\n"
      "scans) against the ground truth, with the same matching and the same tables as storm run.\n"
      "SOURCE is a scenario file (simulated again: same seed, same scans and truth) or a recording\n"
      "folder with a truth.csv (storm replay's layouts). FILE.csv has a header naming at least\n"
      "stamp,id,x,y,z (world frame; stamp = the scan's stamp, s), optionally vx,vy,vz and\n"
      "min_x,min_y,min_z,max_x,max_y,max_z; storm run --out writes this format in detections/.\n"
      "Repeat --detections/--name to compare several files; --detector adds built-in detectors.\n\n"
      "examples:\n  storm run scenarios/ci/box_crossing.yaml --detector storm-ng --out out/box\n"
      "  storm score scenarios/ci/box_crossing.yaml --detections out/box/detections/storm-ng.csv --name "
      "mine\n");
  auto add = opts.add_options();
  add_common(add, "");
  add("detections", "CSV of recorded detections (repeatable)", cxxopts::value<std::vector<std::string>>());
  add("name", "name of each --detections file in the tables (repeatable, in the same order)",
      cxxopts::value<std::vector<std::string>>());
  add("stamp-tolerance", "s between a detection's stamp and its frame's (default 0.001)",
      cxxopts::value<double>());
  add("seconds", "simulated time, s (default: the scenario's duration)", cxxopts::value<double>());
  add("seed", "replace the scenario's seed", cxxopts::value<uint64_t>());
  add("source", "scenario file or recording folder", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"source"});
  opts.positional_help("SCENARIO|RECORDING");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  if (!r.count("source") || r["source"].as<std::vector<std::string>>().size() != 1)
    throw UsageError("name one scenario file or recording folder");
  if (!r.count("detections")) throw UsageError("--detections FILE.csv is required");
  const auto files = r["detections"].as<std::vector<std::string>>();
  const auto names = r.count("name") ? r["name"].as<std::vector<std::string>>() : std::vector<std::string>{};
  if (names.size() != files.size())
    throw UsageError(fmt::format("{} --detections but {} --name: give each file a name", files.size(),
                                 names.size()));
  double tolerance = 1e-3;
  if (r.count("stamp-tolerance")) {
    tolerance = r["stamp-tolerance"].as<double>();
    if (!(tolerance >= 0 && tolerance < 0.05))
      throw UsageError(fmt::format("--stamp-tolerance {}: allowed 0 <= s < 0.05 (half a scan)", tolerance));
  }
  std::vector<DetectorSpec> recorded;
  for (size_t i = 0; i < files.size(); ++i) {
    if (names[i].empty() || is_exec_name(names[i]))
      throw UsageError(fmt::format("--name '{}': a name, not empty and not exec:...", names[i]));
    for (size_t j = 0; j < i; ++j)
      if (names[j] == names[i]) throw UsageError(fmt::format("--name {} given twice", names[i]));
    DetectorSpec s;
    s.name = names[i];
    s.recorded = read_detections_csv(files[i]);
    s.config_source = "recorded: " + files[i];
    s.stamp_tolerance = tolerance;
    recorded.push_back(std::move(s));
  }
  const std::string source = r["source"].as<std::vector<std::string>>().front();
  SourceInfo info;
  std::unique_ptr<FrameSource> src;
  if (std::filesystem::is_directory(source)) {
    if (r.count("seed") || r.count("seconds")) throw UsageError("--seed and --seconds are for scenario files");
    src = recorded_source(source, info);
    if (!src->has_truth())
      throw InputError(fmt::format("{}: no truth.csv: nothing to score the detections against", source));
  } else {
    src = simulated_source(source, seed_of(r), r.count("seconds") ? seconds_flag(r["seconds"].as<double>()) : 0.0, info);
  }
  return run_and_report(*src, info, r, "score", std::move(recorded));
}

}  // namespace storm::harness
