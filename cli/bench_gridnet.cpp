// storm bench gridnet: GridNet's cached inference per scan (the answer, and the work between scans
// storm does for the next one) and its training step, on simulated scans.
#include <chrono>
#include <numeric>
#include <optional>

#include <fmt/format.h>
#include <cxxopts.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/bench.hpp"
#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "common/atomic_file.hpp"
#include "detector/detector.hpp"
#include "harness/frame_from_scan.hpp"
#include "models/dataset.hpp"
#include "models/gridnet.hpp"

namespace storm::cli {

using namespace harness;

namespace {

// A grid as an image, row 0 at the bottom (world y up): probability in grey, the truth's cells red.
void write_grid_png(const std::string& dir, uint64_t k, const models::BevConfig& c,
                    const std::vector<float>& prob, const std::vector<uint8_t>& truth) {
  common::ensure_writable_dir(dir);
  const int n = c.cells, s = 4;
  cv::Mat img(n * s, n * s, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      const size_t i = static_cast<size_t>(row * n + col);
      const double g = std::clamp(prob[i], 0.f, 1.f) * 255.0;
      const cv::Scalar colour = truth[i] ? cv::Scalar(g / 2, g / 2, 255) : cv::Scalar(g, g, g);
      cv::rectangle(img, cv::Rect(col * s, (n - 1 - row) * s, s, s), colour, cv::FILLED);
    }
  cv::imwrite(fmt::format("{}/{:06d}.png", dir, k), img);
}

// storm bench gridnet's training line: `steps` Adam steps on one batch of 8 samples of `in`.
void time_training(models::GridNet& net, const std::vector<models::ScanInput>& in, int steps) {
    const auto& c = net.config();
    std::vector<std::vector<models::Pillars>> pil;
    std::vector<std::vector<Eigen::Vector3d>> vel;
    for (size_t k = 2; k < 10; ++k) {
      pil.emplace_back();
      vel.emplace_back();
      models::make_sample(c.bev, in, k, c.history, pil.back(), vel.back(), c.aligned == 1, c.stride);
    }
    models::Batch b = models::make_batch(c.bev, pil, vel);
    b.target.assign(8 * static_cast<size_t>(c.bev.cells * c.bev.cells), 0.f);
    double train_ms = 0;
    for (int s = 0; s < steps + 2; ++s) {
      const auto t0 = std::chrono::steady_clock::now();
      net.train_step(b, 1e-4);
      if (s >= 2)
        train_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    fmt::print(
        "  training step       {:.1f} ms per batch of 8 ({:.1f} samples/s; pillarisation not included)\n",
        train_ms / steps, 8000.0 * steps / train_ms);
}

// storm bench gridnet's options and help.
VerbOptions bench_gridnet_verb_options() {
  VerbOptions opts(
      "storm bench gridnet",
      "Time GridNet: inference per scan with the encoding cache (one encoder pass and T LSTM steps\n"
      "per new scan), and training samples per second (batch 8, Adam), on simulated scans.\n\n"
      "example:\n  storm bench gridnet --model models/gridnet.pt --threads 1\n");
  auto add = opts.add();
  add("model", "model file (default: a fresh network of the default shape)", cxxopts::value<std::string>());
  add("scenario", "scenario file (default: the bench room)", cxxopts::value<std::string>());
  add("scans", "scans to time (after 5 warm-up scans)", cxxopts::value<int>()->default_value("50"));
  add("steps", "training steps to time (after 2 warm-up steps)", cxxopts::value<int>()->default_value("10"));
  add("threads", "LibTorch threads", cxxopts::value<int>()->default_value("1"));
  add("cpu", "pin to this core (-1: leave it to the scheduler)", cxxopts::value<int>()->default_value("-1"));
  add("png", "also write each scan's grid as DIR/NNNNNN.png (probability in grey, truth boxes in red)",
      cxxopts::value<std::string>());
  add("z-min", "m above the floor: the lowest point the network takes (default: storm's gridnet.z_min, 0.1)",
      cxxopts::value<double>());
  add("no-prepare", "no work between scans (GridNet::prepare, as storm does it): every re-encoding in the answer");
  return opts;
}

}  // namespace

int bench_gridnet(int argc, char** argv) {
  VerbOptions opts = bench_gridnet_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const int scans = r["scans"].as<int>(), steps = r["steps"].as<int>(), threads = r["threads"].as<int>();
  if (scans < 1 || scans > 10000) throw UsageError(fmt::format("--scans {}: allowed 1 .. 10000", scans));
  if (steps < 0 || steps > 1000) throw UsageError(fmt::format("--steps {}: allowed 0 .. 1000", steps));
  if (threads < 1 || threads > 64) throw UsageError(fmt::format("--threads {}: allowed 1 .. 64", threads));
  const double z_min = z_min_flag(r).value_or(detector::GridNetUse{}.z_min);
  pin_to_core(r["cpu"].as<int>());
  models::set_torch_threads(threads);
  const bool prepare = r.count("no-prepare") == 0;
  std::optional<std::string> scenario;
  if (r.count("scenario")) scenario = r["scenario"].as<std::string>();
  BenchWorld bw(scenario, 31, 3, 1, scans + 5);
  sim::Simulator simulator(bw.world(), bw.rig(), bw.cfg);
  std::vector<models::ScanInput> in;
  std::vector<std::vector<sim::ActorTruth>> truth;
  for (int k = 0; k < scans + 5; ++k) {
    const sim::Scan scan = simulator.scan(static_cast<uint64_t>(k));
    in.push_back(detector::gridnet_input(frame_from_scan(scan)));
    truth.push_back(scan.truth);
  }
  models::GridNet net = r.count("model") ? models::GridNet::load(r["model"].as<std::string>())
                                         : models::GridNet(models::GridNetConfig{}, 1);
  net.set_z_min(z_min);  // as storm runs it
  std::vector<double> ms, between_ms;
  int encoded_between = 0, reencoding = 0;  // scans whose answer re-encoded kept scans
  int recurring = 0;                        // answers that ran the older scans' LSTM steps
  Eigen::Vector2d center;
  for (int k = 0; k < scans + 5; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto prob = net.infer(in[static_cast<size_t>(k)], center);
    const auto t1 = std::chrono::steady_clock::now();
    // As storm runs it: after the answer, the work between scans (GridNet::prepare), timed apart.
    const int e = prepare ? net.prepare() : 0;
    const auto t2 = std::chrono::steady_clock::now();
    if (k >= 5) {
      reencoding += net.last_encoded() > 1;
      recurring += net.last_recurred();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      between_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      encoded_between += e;
    }
    if (r.count("png") && !prob.empty()) {
      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
      for (const auto& t : truth[static_cast<size_t>(k)]) boxes.emplace_back(t.box.min, t.box.max);
      write_grid_png(r["png"].as<std::string>(), static_cast<uint64_t>(k), net.config().bev, prob,
                     models::target_grid(net.config().bev, center, boxes));
    }
  }
  const double mean_ms = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
  fmt::print("storm bench gridnet: {} parameters, {} threads, scans of {}\n", net.parameters(), threads,
             bw.what);
  fmt::print("  inference, cached   mean {:.2f} ms  median {:.2f}  p95 {:.2f} per scan (the answer's latency; "
             "{:.1f} % of the answers re-encoded kept scans, {:.1f} % ran the LSTM over the older ones)\n",
             mean_ms, percentile(ms, 0.5), percentile(ms, 0.95), 100.0 * reencoding / scans,
             100.0 * recurring / scans);
  if (prepare) {
    const double mean_between =
        std::accumulate(between_ms.begin(), between_ms.end(), 0.0) / static_cast<double>(between_ms.size());
    fmt::print("  between scans       mean {:.2f} ms  p95 {:.2f} per scan ({:.2f} scans re-encoded per scan for "
               "the next grid); work in all mean {:.2f} ms per scan\n",
               mean_between, percentile(between_ms, 0.95), static_cast<double>(encoded_between) / scans,
               mean_ms + mean_between);
  }
  if (steps > 0) time_training(net, in, steps);
  return 0;
}

}  // namespace storm::cli
