// storm bench replay: a recording (a ROS 1 bag, a ROS 2 MCAP / SQLite, or a KITTI / PCD folder) read and decoded and run through
// one detector, one thread: ms per scan for each, and the real-time factor against the scans' own
// spacing (a bag of a 10 Hz Mid-360: 100 ms a scan).
#include <sched.h>

#include <chrono>
#include <numeric>

#include <fmt/format.h>

#include "cli/bench.hpp"
#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "cli/recording.hpp"
#include "harness/run.hpp"

namespace storm::cli {

using namespace harness;

// storm bench replay's options and help.
static VerbOptions bench_replay_verb_options() {
  VerbOptions opts("storm bench replay",
                   "Time storm replay's work on a recording, one thread: reading and decoding each scan\n"
                   "(for a bag: the chunk, the PointCloud2 or CustomMsg, the per-point poses; for ROS 2 also\n"
                   "the CDR) and the\n"
                   "detector on it; the real-time factor is the recording's duration over the time taken.\n\n"
                   "example:\n  storm simulate scenarios/paper/humans_16.yaml --format rosbag --out out/h16\n"
                   "  storm bench replay out/h16/humans_16.bag --detector storm-ng --cpu 0\n"
                   "  storm simulate scenarios/paper/humans_16.yaml --format mcap --out out/h16\n"
                   "  storm bench replay out/h16/humans_16.mcap --detector storm-ng --cpu 0\n");
  auto add = opts.add();
  add("detector", "a built-in detector (storm-ng, dynablox, lvdot-nc, storm)",
      cxxopts::value<std::string>()->default_value("storm-ng"));
  add("cpu", "pin to this core (-1: leave it to the scheduler)", cxxopts::value<int>()->default_value("-1"));
  add_bag_flags(add);
  add("quiet", "no summary of what the bag gave");
  add("recording", "bag(s) or recording folder", cxxopts::value<std::vector<std::string>>());
  opts.positional("recording", "BAG... | DIR");
  return opts;
}

int bench_replay(int argc, char** argv) {
  VerbOptions opts = bench_replay_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (!r.count("recording")) throw UsageError("name a bag or a recording folder");
  pin_to_core(r["cpu"].as<int>());
  SourceInfo info;
  auto src = open_recording(r["recording"].as<std::vector<std::string>>(), r, info, r.count("quiet") > 0);
  const std::string name = r["detector"].as<std::string>();
  auto specs = detector_specs(name);
  if (specs.size() != 1 || specs.front().exec) throw UsageError(fmt::format("--detector {}: name one built-in detector", name));
  auto det = make_detector(specs.front());
  std::vector<double> read, run;
  size_t points = 0;
  const auto ms_since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (uint64_t k = 0; k < src->frames(); ++k) {
    auto t0 = std::chrono::steady_clock::now();
    const SourceFrame f = src->get(k);
    read.push_back(ms_since(t0));
    points += f.frame.points.size();
    t0 = std::chrono::steady_clock::now();
    (void)det->process(f.frame);
    run.push_back(ms_since(t0));
  }
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); };
  const double total_s = (std::accumulate(read.begin(), read.end(), 0.0) + std::accumulate(run.begin(), run.end(), 0.0)) / 1000;
  fmt::print("storm bench replay: {} on {} ({} scans, {:.1f} s, {:.0f} points a scan), one thread on core {}\n", name,
             info.file, src->frames(), info.duration, static_cast<double>(points) / double(src->frames()), sched_getcpu());
  fmt::print("  reading ms per scan  mean {:.3f}  median {:.3f}  p95 {:.3f}\n", mean(read), percentile(read, 0.5),
             percentile(read, 0.95));
  fmt::print("  {} ms per scan  mean {:.3f}  median {:.3f}  p95 {:.3f}\n", name, mean(run), percentile(run, 0.5),
             percentile(run, 0.95));
  fmt::print("  real-time factor     {:.1f}x ({:.1f} s of scans in {:.2f} s)\n", info.duration / total_s, info.duration,
             total_s);
  return 0;
}

}  // namespace storm::cli
