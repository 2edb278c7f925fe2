// storm bench: per-scan timings of the product's stages, printed with what was measured.
#include <sched.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <numeric>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "detector/detector.hpp"
#include "detector/storm_ng.hpp"
#include "harness/detector_config.hpp"
#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "harness/frame_from_scan.hpp"
#include "harness/source.hpp"

#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/builtin_scenes.hpp"
#include "sim/person_detector.hpp"
#include "sim/camera.hpp"
#include "cli/bench.hpp"
#include "harness/detector_config.hpp"

namespace storm::cli {

using namespace harness;

// --cpu N: benchmarks on one named core (this VM's cores differ in speed); -1 leaves it open.
void pin_to_core(int cpu) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0)
    throw UsageError(fmt::format("--cpu {}: cannot pin to that core", cpu));
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
}

BenchWorld::BenchWorld(const std::optional<std::string>& scenario, int obstacles, int movers, uint64_t seed,
                       int frames) {
  cfg.seed = seed;
  if (scenario) {
    built.emplace(scenarios::build_scenario(scenarios::load_scenario(*scenario), seed));
    if (built->frames() < static_cast<uint64_t>(frames))
      throw UsageError(fmt::format("--scans: the scenario has only {} scans, {} needed with the warm-up",
                                   built->frames(), frames));
    cfg = built->sim_config;
    what = fmt::format("scenario {} ({} obstacles, {} actors)", built->spec.name, built->obstacles.size(),
                       built->world.bodies().size());
  } else {
    bench.emplace(sim::make_bench_scene(obstacles, movers, seed, (frames + 1) / 10.0));
    what = fmt::format("{} obstacles, {} moving boxes", obstacles, movers);
  }
}

namespace {

// storm bench sim's options and help.
static VerbOptions bench_sim_verb_options() {
  VerbOptions opts("storm bench sim",
                        "Time the Mid-360 simulator: ms per 20k-point scan and the real-time factor in a\n"
                        "10 x 10 m room with obstacles and moving bodies, on one core.\n\n"
                        "example:\n  storm bench sim --scans 300 --obstacles 31 --movers 3\n");
  auto add = opts.add();
  add("scans", "scans to time (after 10 warm-up scans)", cxxopts::value<int>()->default_value("200"));
  add("obstacles", "static obstacles", cxxopts::value<int>()->default_value("31"));
  add("movers", "moving bodies", cxxopts::value<int>()->default_value("3"));
  add("scenario", "time this scenario file's world instead of the bench room", cxxopts::value<std::string>());
  add("seed", "layout and noise seed", cxxopts::value<uint64_t>()->default_value("1"));
  add("cpu", "pin to this core (-1: leave it to the scheduler); a VM's cores can differ in speed",
      cxxopts::value<int>()->default_value("-1"));
  return opts;
}

int bench_sim(int argc, char** argv) {
  VerbOptions opts = bench_sim_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const int scans = r["scans"].as<int>();
  if (scans < 1 || scans > 100000) throw UsageError(fmt::format("--scans {}: allowed 1 .. 100000", scans));
  pin_to_core(r["cpu"].as<int>());
  constexpr int kWarmup = 10;
  std::optional<std::string> scenario;
  if (r.count("scenario")) scenario = r["scenario"].as<std::string>();
  BenchWorld bw(scenario, r["obstacles"].as<int>(), r["movers"].as<int>(), r["seed"].as<uint64_t>(),
                scans + kWarmup);
  const sim::SimulatorConfig& cfg = bw.cfg;
  const std::string& what = bw.what;
  sim::Simulator simulator(bw.world(), bw.rig(), cfg);
  std::vector<double> total, prepare, motion, cast, points, camera_ms, people_ms;
  size_t n_points = 0;
  // The RGB-D camera (the scenario's, or the default one), one frame at the end of each scan.
  const sim::CameraConfig cam_cfg = bw.built ? bw.built->camera : scenarios::camera_config({});
  const sim::PersonDetectorConfig people_cfg =
      bw.built ? bw.built->person_detector : scenarios::person_detector_config({});
  sim::Camera camera(cam_cfg, cfg.seed);
  sim::CameraFrame f;
  for (int k = 0; k < scans + kWarmup; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const sim::Scan s = simulator.scan(static_cast<uint64_t>(k));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // The latest camera frame at or before the scan's stamp, in the scan's world interval (as a job renders it).
    const uint64_t j = cam_cfg.latest_frame(s.stamp).value_or(0);
    const double tc = cam_cfg.frame_stamp(j);
    const float ray_time = sim::interval_time(tc, s.t_start, s.stamp);
    camera.render(bw.world(), j, bw.rig().pose(tc) * cam_cfg.T_sensor_camera, ray_time, f);
    const auto t1 = std::chrono::steady_clock::now();
    const auto boxes =
        sim::detect_people(people_cfg, bw.world(), f, sim::actors_in_view(bw.world(), f, ray_time, tc), cfg.seed);
    const double pm = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    if (k < kWarmup) continue;
    camera_ms.push_back(camera.last_ms());
    people_ms.push_back(pm);
    total.push_back(ms);
    prepare.push_back(simulator.last_timing().prepare_ms);
    motion.push_back(simulator.last_timing().motion_ms);
    cast.push_back(simulator.last_timing().cast_ms);
    points.push_back(simulator.last_timing().points_ms);
    n_points += s.points.size();
  }
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  };
  fmt::print("storm bench sim: {} scans of {} firings, {}, noise on, one thread on core {}\n", scans,
             cfg.sensor.points_per_frame(), what, sched_getcpu());
  fmt::print("  points per scan      {:.0f}\n", double(n_points) / scans);
  fmt::print("  ms per scan          mean {:.3f}  median {:.3f}  p95 {:.3f}\n", mean(total),
             percentile(total, 0.5), percentile(total, 0.95));
  fmt::print(
      "    prepare (poses, rays, noise)  {:.3f}\n      of which moving parts placed {:.3f}\n"
      "    cast (Embree)                 {:.3f}\n    returns + ground truth        {:.3f}\n",
      mean(prepare), mean(motion), mean(cast), mean(points));
  fmt::print("  real-time factor     {:.0f}x (100 ms of sensor time per scan)\n", 100.0 / mean(total));
  fmt::print("  camera frame {}x{}   mean {:.3f}  median {:.3f}  p95 {:.3f} ms (rays, Embree, depth noise)\n",
             cam_cfg.intrinsics.width, cam_cfg.intrinsics.height, mean(camera_ms), percentile(camera_ms, 0.5),
             percentile(camera_ms, 0.95));
  fmt::print("    person boxes (silhouettes, model)  mean {:.3f} ms\n", mean(people_ms));
  const auto st = sim::pattern_stats(sim::Mid360Pattern(cfg.sensor), cfg.sensor);
  fmt::print("  pattern: band shares");
  for (double b : st.band_share) fmt::print(" {:.3f}", b);
  fmt::print(
      " (Mid-360: 0.21 0.17 0.18 0.16 0.15 0.13)\n  pattern: 2x2 deg coverage one frame {:.1f} %, two "
      "frames {:.1f} %, one second {:.1f} % (Mid-360: 92.7 %, 96.2 %)\n",
      100 * st.coverage_frame, 100 * st.coverage_two_frames, 100 * st.coverage_second);
  return 0;
}

// storm bench mos's options and help.
// storm bench detector's report: the per-scan time and each stage's mean, in the detector's words.
static void print_stage_times(const std::string& name, int scans, const std::string& what,
                              const std::vector<std::vector<double>>& t, size_t tracks) {
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); };
  fmt::print("storm bench detector: {} on {} scans of {}, one thread on core {}\n", name, scans, what, sched_getcpu());
  fmt::print("  ms per scan          mean {:.3f}  median {:.3f}  p95 {:.3f}\n", mean(t[0]), percentile(t[0], 0.5),
             percentile(t[0], 0.95));
  using Labels = std::array<const char*, 4>;
  const Labels labels = name == "dynablox" ? Labels{"preprocessing, point map", "ever-free pass + TSDF", "clustering", "tracking"}
                        : name.rfind("lvdot", 0) == 0
                            ? Labels{"cloud (crop, thinning, voxels)", "depth branch (DBSCAN, UV)", "LiDAR DBSCAN",
                                     "fusion, tracking, classifying"}
                            : Labels{"pre-processing", "MOS (de-skew, occupancy grid)", "clustering + filters",
                                     "tracking (Algorithm 1, EKF)"};
  for (size_t k = 0; k < 4; ++k) fmt::print("    {:<32}{:.3f}\n", labels[k], mean(t[k + 1]));
  fmt::print("  tracks reported      {:.2f} per scan\n", static_cast<double>(tracks) / scans);
}

static VerbOptions bench_mos_verb_options() {
  VerbOptions opts(
      "storm bench detector",
      "Time a detector's stages (default STORM NG: moving-object segmentation on the temporal\n"
      "occupancy grid, 0.2 m voxels, 11 m radius; clustering; tracking) on simulated scans, one\n"
      "thread (scans simulated first).\n\n"
      "example:\n  storm bench detector --scenario scenarios/paper/humans_16.yaml --scans 200\n"
      "  storm bench detector --detector dynablox --cpu 1\n"
      "  storm bench detector --detector storm --scenario scenarios/platform/fast.yaml --scans 200 --rate 10 \\\n"
      "    --cpu 0 --gridnet-cpu 1\n");
  auto add = opts.add();
  add("detector", "a built-in detector (storm-ng, dynablox, lvdot-nc, lvdot, storm)",
      cxxopts::value<std::string>()->default_value("storm-ng"));
  add("scenario", "scenario file (default: the bench room, 31 obstacles, 3 moving boxes; lvdot needs one)",
      cxxopts::value<std::string>());
  add("scans", "scans to time (after 10 warm-up scans)", cxxopts::value<int>()->default_value("100"));
  add("cpu", "pin to this core (-1: leave it to the scheduler)", cxxopts::value<int>()->default_value("-1"));
  add("detector-config", "YAML overrides of the detector's configuration (detector/README.md)",
      cxxopts::value<std::string>());
  add("gridnet-cpu", "storm: pin GridNet's thread to this core (gridnet.cpu; -1: the configuration's)",
      cxxopts::value<int>()->default_value("-1"));
  add("rate", "feed the scans at this rate, Hz, as a sensor does (0: back to back); storm does GridNet's "
      "work for the next scan in the time between",
      cxxopts::value<double>()->default_value("0"));
  return opts;
}

// The detector to time: its defaults or --detector-config, GridNet's thread pinned by --gridnet-cpu.
std::unique_ptr<detector::Detector> bench_detector(const cxxopts::ParseResult& r, const std::string& name) {
  std::unique_ptr<detector::Detector> det;
  const int gridnet_cpu = r["gridnet-cpu"].as<int>();
  if (const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      gridnet_cpu < -1 || gridnet_cpu >= cores)
    throw UsageError(fmt::format("--gridnet-cpu {}: allowed -1 (the configuration's) or a core 0 .. {}", gridnet_cpu,
                                 cores - 1));
  if (gridnet_cpu != -1 && name != "storm")
    throw UsageError(fmt::format("--gridnet-cpu {}: only storm has a GridNet thread (--detector {})", gridnet_cpu, name));
  try {
    auto cfg = r.count("detector-config") ? load_detector_config(r["detector-config"].as<std::string>(), name)
                                          : detector::default_config(name);
    if (gridnet_cpu != -1) cfg.gridnet.cpu = gridnet_cpu;
    det = detector::make_detector(name, cfg);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--detector {}", e.what()));
  }
  return det;
}

int bench_mos(int argc, char** argv) {
  VerbOptions opts = bench_mos_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const int scans = r["scans"].as<int>();
  if (scans < 1 || scans > 10000) throw UsageError(fmt::format("--scans {}: allowed 1 .. 10000", scans));
  pin_to_core(r["cpu"].as<int>());
  constexpr int kWarmup = 10;
  std::optional<std::string> scenario;
  if (r.count("scenario")) scenario = r["scenario"].as<std::string>();
  const std::string name = r["detector"].as<std::string>();
  BenchWorld bw(scenario, 31, 3, 1, scans + kWarmup);
  std::string what = bw.what;
  std::vector<detector::Frame> frames;
  if (detector::uses_truth(name))
    throw UsageError(fmt::format("--detector {}: a diagnostic fed with ground truth; bench times the detectors", name));
  const auto det = bench_detector(r, name);  // on the scans below: Table III's rows per scan
  if (detector::uses_camera(name)) {  // frames with the camera's, as a job makes them
    if (!scenario) throw UsageError(fmt::format("--detector {} uses the camera: name a --scenario", name));
    SourceInfo info;
    auto src = simulated_source(*scenario, 1, (scans + kWarmup) / 10.0, info, 0, true);
    for (int k = 0; k < scans + kWarmup; ++k) frames.push_back(src->get(static_cast<uint64_t>(k)).frame);
    what += ", with its camera";
  } else {
    sim::Simulator simulator(bw.world(), bw.rig(), bw.cfg);
    for (int k = 0; k < scans + kWarmup; ++k)
      frames.push_back(frame_from_scan(simulator.scan(static_cast<uint64_t>(k))));
  }
  detector::Detector& detector = *det;
  const double rate = r["rate"].as<double>();
  if (!(rate >= 0 && rate <= 1000)) throw UsageError(fmt::format("--rate {}: allowed 0 (back to back) .. 1000 Hz", rate));
  std::vector<double> total, pre, mos, clustering, fusion, gridnet;
  size_t tracks = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < scans + kWarmup; ++k) {
    if (rate > 0)
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(k / rate)));
    const auto t0 = std::chrono::steady_clock::now();
    tracks += detector.process(frames[static_cast<size_t>(k)]).size();
    const double dt =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (k < kWarmup) {
      tracks = 0;
      continue;
    }
    total.push_back(dt);
    pre.push_back(detector.last_times().preprocess);
    mos.push_back(detector.last_times().mos);
    clustering.push_back(detector.last_times().clustering);
    fusion.push_back(detector.last_times().fusion);
    gridnet.push_back(detector.last_times().gridnet);
  }
  if (rate > 0) what += fmt::format(", fed at {:g} Hz", rate);
  print_stage_times(name, scans, what, {total, pre, mos, clustering, fusion}, tracks);
  if (name == "storm")
    fmt::print("  GridNet (its thread) mean {:.3f}  median {:.3f}  p95 {:.3f} (the answer; its work for the next scan "
               "{})\n",
               std::accumulate(gridnet.begin(), gridnet.end(), 0.0) / static_cast<double>(gridnet.size()),
               percentile(gridnet, 0.5), percentile(gridnet, 0.95),
               rate > 0 ? "between scans" : "waited for at the next scan, as scans come back to back");
  if (const std::string a = detector.activity(); !a.empty()) fmt::print("  stages               {}\n", a);
  return 0;
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  const std::string what = argc >= 2 ? argv[1] : "";
  if (what == "sim") return bench_sim(argc - 1, argv + 1);
  if (what == "detector" || what == "mos") return bench_mos(argc - 1, argv + 1);
  if (what == "gridnet") return bench_gridnet(argc - 1, argv + 1);
  if (what == "replay") return bench_replay(argc - 1, argv + 1);
  if (what == "--help" || what == "-h" || what.empty()) {
    fmt::print(
        "usage: storm bench <target> [options]\n\ntargets:\n  sim    the Mid-360 simulator, ms per scan\n"
        "  detector  STORM NG's stages (MOS, clustering, tracking), ms per scan (alias: mos)\n"
        "  gridnet   GridNet inference per scan (cached) and training samples per second\n"
        "  replay    a recording or bag read and run through a detector: ms per scan, real-time factor\n\n"
        "example:\n  storm bench sim --scans 300\n");
    return what.empty() ? 2 : 0;
  }
  throw UsageError(fmt::format("unknown bench target '{}': allowed sim, detector, gridnet, replay", what));
}

}  // namespace storm::cli
