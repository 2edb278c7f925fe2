// storm simulate / storm demo: run the simulator over a scene and write or summarise its scans.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "detector/detector.hpp"
#include "harness/cli.hpp"
#include "harness/detector_config.hpp"
#include "harness/frame_from_scan.hpp"
#include "harness/scoring.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/builtin_scenes.hpp"
#include "sim/writers.hpp"

namespace storm::harness {

namespace {

struct SimulateOptions {
  double seconds = 5.0;
  std::optional<uint64_t> seed;  // replaces the scene's
  bool noise = true;
  bool per_scan = true;
  std::optional<std::string> out;
  sim::ScanFormat format = sim::ScanFormat::kitti;
};

uint64_t frames_for(double seconds, double frame_rate) {
  const double min_seconds = 1.0 / frame_rate;
  if (!(seconds >= min_seconds - 1e-9 && seconds <= 3600))
    throw UsageError(fmt::format("--seconds {}: allowed {} <= seconds <= 3600 (at least one frame)", seconds,
                                 min_seconds));
  return static_cast<uint64_t>(std::floor(seconds * frame_rate + 1e-9));
}

int simulate_scene(const std::string& name, sim::World& world, const sim::SensorRig& rig,
                   sim::SimulatorConfig cfg, const SimulateOptions& o) {
  if (o.seed) cfg.seed = *o.seed;
  if (!o.noise) {
    cfg.sensor.range_sigma = 0;
    cfg.sensor.angle_sigma_deg = 0;
  }
  sim::Simulator simulator(world, rig, cfg);
  const uint64_t frames = frames_for(o.seconds, cfg.sensor.frame_rate);
  simulator.check_covers(frames);
  std::optional<sim::SequenceWriter> writer;
  if (o.out) writer.emplace(*o.out, o.format);

  const auto& bodies = world.bodies();
  if (o.per_scan) {
    fmt::print("{:>5} {:>9} {:>7} {:>7} {:>7}", "frame", "stamp[s]", "points", "static", "moving");
    for (const auto& b : bodies) fmt::print(" {:>10}", b.name.substr(0, 10));
    fmt::print(" {:>7}\n", "ms");
  }
  double total_ms = 0, total_points = 0;
  for (uint64_t k = 0; k < frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const sim::Scan scan = simulator.scan(k);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total_ms += ms;
    total_points += static_cast<double>(scan.points.size());
    if (writer) writer->write(scan);
    if (o.per_scan) {
      size_t moving = 0;
      for (const auto& t : scan.truth) moving += t.returns;
      fmt::print("{:>5} {:>9.6f} {:>7} {:>7} {:>7}", k, scan.stamp, scan.points.size(),
                 scan.points.size() - moving, moving);
      for (uint32_t id = 1; id <= bodies.size(); ++id) {
        const auto t =
            std::find_if(scan.truth.begin(), scan.truth.end(), [id](const auto& a) { return a.id == id; });
        fmt::print(" {:>10}", t == scan.truth.end() ? std::string("-") : std::to_string(t->returns));
      }
      fmt::print(" {:>7.2f}\n", ms);
    }
  }
  if (writer) writer->finish();
  const double sim_seconds = static_cast<double>(frames) / cfg.sensor.frame_rate;
  fmt::print(
      "{}: {} scans ({:.1f} s simulated), {:.0f} points per scan, {:.2f} ms per scan, "
      "real-time factor {:.0f}x (wall {:.2f} s, one thread){}\n",
      name, frames, sim_seconds, total_points / std::max<double>(1.0, double(frames)),
      total_ms / std::max<double>(1.0, double(frames)), sim_seconds / (total_ms / 1000.0), total_ms / 1000.0,
      o.out ? fmt::format("; written to {}", *o.out) : std::string());
  return 0;
}

}  // namespace

int cmd_simulate(int argc, char** argv) {
  cxxopts::Options opts(
      "storm simulate",
      "Simulate Mid-360 scans of a scenario (or the built-in demo room) and write them with\n"
      "exact ground truth.\n\n"
      "examples:\n  storm simulate scenarios/paper/humans_16.yaml --out out/h16\n"
      "  storm simulate --demo --seconds 5 --out out/demo\n"
      "  storm simulate --demo --format pcd --out out/demo-pcd\n\n"
      "The folder gets velodyne/ and labels/ (SemanticKITTI style) or NNNNNN.pcd, plus\n"
      "poses.txt, times.txt, calib.txt, odometry.csv and truth.csv (see sim/README.md).\n");
  auto add = opts.add_options();
  add("demo", "simulate the built-in demo room");
  add("seconds", "simulated time, s (default: the scenario's duration; 5 for the demo)",
      cxxopts::value<double>());
  add("out", "output folder (required)", cxxopts::value<std::string>());
  add("format", "kitti or pcd", cxxopts::value<std::string>()->default_value("kitti"));
  add("seed", "replace the seed of all randomness (layout, paths, noise)", cxxopts::value<uint64_t>());
  add("no-noise", "turn range and angle noise off");
  add("quiet", "no per-scan lines");
  add("h,help", "show this help");
  add("scenario", "scenario file", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"scenario"});
  opts.positional_help("SCENARIO | --demo");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  const bool demo = r.count("demo") > 0;
  std::vector<std::string> files;
  if (r.count("scenario")) files = r["scenario"].as<std::vector<std::string>>();
  if (demo == !files.empty()) throw UsageError("name one scenario file, or pass --demo");
  if (files.size() > 1) throw UsageError("name one scenario file (storm scenario check takes several)");
  if (!r.count("out")) throw UsageError("--out DIR is required");
  SimulateOptions o;
  if (r.count("seed")) o.seed = r["seed"].as<uint64_t>();
  o.noise = !r.count("no-noise");
  o.per_scan = !r.count("quiet");
  o.out = r["out"].as<std::string>();
  try {
    o.format = sim::parse_scan_format(r["format"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (demo) {
    o.seconds = r.count("seconds") ? r["seconds"].as<double>() : 5.0;
    frames_for(o.seconds, 10.0);  // reject a bad --seconds before building anything
    auto scene = sim::make_demo_scene(o.seconds + 0.2);
    sim::SimulatorConfig cfg;
    cfg.seed = 1;
    return simulate_scene(scene.name, scene.world, scene.rig, cfg, o);
  }
  auto built = scenarios::build_scenario(scenarios::load_scenario(files.front()), o.seed);
  o.seconds = r.count("seconds") ? r["seconds"].as<double>() : built.spec.duration;
  if (o.seconds > built.spec.duration + 1e-9)
    throw UsageError(fmt::format("--seconds {}: allowed up to the scenario's duration ({} s)", o.seconds,
                                 built.spec.duration));
  frames_for(o.seconds, built.sim_config.sensor.frame_rate);
  return simulate_scene(built.spec.name, built.world, built.rig, built.sim_config, o);
}

int cmd_demo(int argc, char** argv) {
  cxxopts::Options opts(
      "storm demo",
      "The built-in demo: simulate the demo room (a closed room, a table, a pillar, boxes and\n"
      "one moving box) or a scenario file, feed the identical scans to every available detector,\n"
      "and score them against the exact ground truth in the layout of the paper's Table I.\n\n"
      "examples:\n  storm demo --seconds 5\n  storm demo --scenario scenarios/paper/humans_16.yaml --seconds "
      "30 --quiet\n");
  auto add = opts.add_options();
  add("scenario", "a scenario file instead of the demo room", cxxopts::value<std::string>());
  add("seconds", "simulated time, s (default: 5, or the scenario's duration)", cxxopts::value<double>());
  add("seed", "seed of all randomness (default: 1, or the scenario's)", cxxopts::value<uint64_t>());
  add("burn-in", "s at the start left out of the scores (default: 2, or the scenario's)",
      cxxopts::value<double>());
  add("detector-config", "YAML overrides of the detectors' configurations (see detector/README.md)",
      cxxopts::value<std::string>());
  add("quiet", "no per-scan lines");
  add("h,help", "show this help");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  std::optional<sim::BuiltinScene> demo;
  std::optional<scenarios::BuiltScenario> built;
  sim::SimulatorConfig cfg;
  double seconds = 5.0, burn_in = 2.0;
  std::string title = "demo";
  std::optional<uint64_t> seed;
  if (r.count("seed")) seed = r["seed"].as<uint64_t>();
  if (r.count("scenario")) {
    built.emplace(scenarios::build_scenario(scenarios::load_scenario(r["scenario"].as<std::string>()), seed));
    cfg = built->sim_config;
    seconds = built->spec.duration;
    burn_in = built->spec.burn_in;
    title = built->spec.name;
  } else {
    cfg.seed = seed.value_or(1);
  }
  if (r.count("seconds")) seconds = r["seconds"].as<double>();
  if (r.count("burn-in")) burn_in = r["burn-in"].as<double>();
  const uint64_t frames = frames_for(seconds, 10.0);
  if (built && seconds > built->spec.duration + 1e-9)
    throw UsageError(fmt::format("--seconds {}: allowed up to the scenario's duration ({} s)", seconds,
                                 built->spec.duration));
  if (!(burn_in >= 0 && burn_in < seconds))
    throw UsageError(fmt::format("--burn-in {}: allowed 0 <= burn-in < --seconds ({})", burn_in, seconds));
  if (!built) demo.emplace(sim::make_demo_scene(seconds + 0.2));
  sim::Simulator simulator(built ? built->world : demo->world, built ? built->rig : demo->rig, cfg);
  simulator.check_covers(frames);
  std::vector<std::unique_ptr<detector::Detector>> detectors;
  for (const auto& name : detector::available_detectors())
    detectors.push_back(r.count("detector-config")
                            ? detector::make_detector(
                                  name, load_detector_config(r["detector-config"].as<std::string>(), name))
                            : detector::make_detector(name));
  constexpr double kDist[3] = {0.75, 0.5, 0.25};
  std::vector<std::array<Counts, 3>> counts(detectors.size());
  std::vector<double> det_ms(detectors.size(), 0.0);
  double sim_ms = 0;
  size_t scored = 0;
  const bool quiet = r.count("quiet") > 0;
  if (!quiet) {
    fmt::print("{:>5} {:>9} {:>7} {:>9} {:>7}", "frame", "stamp[s]", "points", "on-actors", "sim ms");
    for (const auto& d : detectors) fmt::print(" {:>16}", d->name() + " tracks/ms");
    fmt::print("\n");
  }
  for (uint64_t k = 0; k < frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const sim::Scan scan = simulator.scan(k);
    const double s_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    sim_ms += s_ms;
    const detector::Frame frame = frame_from_scan(scan);  // the same scan for every detector
    std::vector<Eigen::Vector3d> truth;
    for (const auto& t : scan.truth) truth.push_back(t.center);
    if (!quiet)
      fmt::print("{:>5} {:>9.6f} {:>7} {:>8} {:>7.2f}", k, scan.stamp, scan.points.size(),
                 scan.truth.front().returns, s_ms);
    for (size_t d = 0; d < detectors.size(); ++d) {
      const auto t1 = std::chrono::steady_clock::now();
      const auto tracks = detectors[d]->process(frame);
      const double d_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
      det_ms[d] += d_ms;
      std::vector<Eigen::Vector3d> dets;
      for (const auto& t : tracks) dets.push_back(t.position);
      if (scan.stamp >= burn_in)
        for (int j = 0; j < 3; ++j) counts[d][static_cast<size_t>(j)] += match_frame(truth, dets, kDist[j]);
      if (!quiet) fmt::print(" {:>9} {:>6.2f}", tracks.size(), d_ms);
    }
    if (!quiet) fmt::print("{}\n", scan.stamp < burn_in ? "  (burn-in)" : "");
    scored += scan.stamp >= burn_in;
  }
  fmt::print("\n{}: {} scans ({:.1f} s), {} scored after {:.1f} s of burn-in; simulation {:.2f} ms per scan",
             title, frames, static_cast<double>(frames) / 10.0, scored, burn_in,
             sim_ms / static_cast<double>(frames));
  for (size_t d = 0; d < detectors.size(); ++d)
    fmt::print(", {} {:.2f} ms", detectors[d]->name(), det_ms[d] / static_cast<double>(frames));
  fmt::print("\n\n{:<10}", "");
  for (double d : kDist) fmt::print(" | {:^35}", fmt::format("DistThresh = {:.2f} m", d));
  fmt::print("\n{:<10}", "Method");
  for (int d = 0; d < 3; ++d)
    fmt::print(" | {:>10} {:>7} {:>6} {:>8}", "Precision", "Recall", "F1", "PosErr");
  fmt::print("\n");
  // Best per column marked with '*' (highest, or lowest for the position error).
  std::vector<std::array<Metrics, 3>> m(detectors.size());
  for (size_t d = 0; d < detectors.size(); ++d)
    for (size_t j = 0; j < 3; ++j) m[d][j] = metrics(counts[d][j]);
  auto value = [&](size_t d, size_t j, int col) {
    return col == 0 ? m[d][j].precision : col == 1 ? m[d][j].recall : col == 2 ? m[d][j].f1 : m[d][j].pos_err;
  };
  for (size_t d = 0; d < detectors.size(); ++d) {
    fmt::print("{:<10}", detectors[d]->name());
    for (size_t j = 0; j < 3; ++j) {
      fmt::print(" |");
      for (int col = 0; col < 4; ++col) {
        bool best = true;
        for (size_t e = 0; e < detectors.size(); ++e) {
          const bool other_better = col == 3 ? (m[e][j].tp > 0 && value(e, j, col) < value(d, j, col))
                                             : value(e, j, col) > value(d, j, col);
          best = best && !other_better;
        }
        if (col == 3 && m[d][j].tp == 0) best = false;
        const int width = col == 0 ? 10 : col == 1 ? 7 : col == 2 ? 6 : 8;
        fmt::print(" {:>{}}", fmt::format("{:.2f}{}", value(d, j, col), best ? "*" : " "), width);
      }
    }
    fmt::print("\n");
  }
  fmt::print("(* best in its column; the full STORM, with GridNet, arrives with later work)\n");
  return 0;
}

}  // namespace storm::harness
