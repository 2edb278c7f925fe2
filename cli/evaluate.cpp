// storm evaluate: GridNet measured where it matters (issue 17): cell scores against the dataset's
// targets, blobs and false blobs per scan, and the share of storm-ng's missed visible movers that
// a GridNet blob would recover, on the validation and test splits of a dataset.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>
#include <filesystem>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "detector/detector.hpp"
#include "common/atomic_file.hpp"
#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "harness/progress.hpp"
#include "harness/run.hpp"
#include "harness/source.hpp"
#include "models/dataset.hpp"
#include "models/gridnet.hpp"

namespace storm::cli {

using namespace harness;

namespace fs = std::filesystem;

namespace {

struct EvalCounts {
  size_t scans = 0, tp = 0, fp = 0, fn = 0;  // cells at the threshold, against the dataset's targets
  size_t blobs = 0, false_blobs = 0;         // blobs: components of >= min_cells cells
  size_t far_blobs = 0;                      // false and more than 1 m from every actor, moving or not
  size_t visible = 0, ng_missed = 0, recovered = 0, ng_hit = 0;
  size_t few_missed = 0, few_recovered = 0;  // of the misses, movers with fewer than kFewReturns returns
  // --peaks: storm-ng's misses by GridNet's highest cell within the gate (bins of kPeakBins), the
  // misses with a cell at the threshold within kNear but none within the gate, and for those the
  // offset of the nearest such cell along the mover's motion (m; < 0: behind it).
  std::array<size_t, 5> peak_bins{};
  size_t displaced = 0;
  std::vector<double> offsets;
  std::string rows;  // --frames: one CSV row per visible mover and scan
  EvalCounts& operator+=(const EvalCounts& o) {
    for (size_t b = 0; b < peak_bins.size(); ++b) peak_bins[b] += o.peak_bins[b];
    displaced += o.displaced;
    offsets.insert(offsets.end(), o.offsets.begin(), o.offsets.end());
    rows += o.rows;
    scans += o.scans, tp += o.tp, fp += o.fp, fn += o.fn, blobs += o.blobs, false_blobs += o.false_blobs;
    far_blobs += o.far_blobs, visible += o.visible, ng_missed += o.ng_missed, recovered += o.recovered;
    ng_hit += o.ng_hit, few_missed += o.few_missed, few_recovered += o.few_recovered;
    return *this;
  }
};

// A mover seen by fewer returns than this is a "few" miss: under the occupancy grid's clusters,
// and one or two cells in GridNet's grid.
constexpr int kFewReturns = 10;
double xy_dist(const Eigen::Vector3d& a, const Eigen::Vector2d& b) { return (a.head<2>() - b).norm(); }

// --peaks' bins of the highest cell probability within the gate: [0, 0.1), [0.1, 0.3), [0.3, 0.5),
// [0.5, the threshold), at or over the threshold (a blob under --min-cells, or one the gate misses).
constexpr std::array<double, 3> kPeakEdges{0.1, 0.3, 0.5};
constexpr double kNear = 1.5;  // m: a cell at the threshold this near a miss, outside the gate, is displaced

// GridNet's answer around one mover: its peak within the gate, and the nearest cell at the
// threshold within kNear (its distance, kNear when none, and its offset along the motion).
struct NearMover {
  double peak = 0, nearest = kNear, offset = 0;
};
NearMover near_mover(const models::BevConfig& bev, const Eigen::Vector2d& center, const std::vector<float>& prob,
                     const TruthObject& t, double threshold, double gate) {
  const Eigen::Vector2d at = t.center.head<2>();
  NearMover m;
  Eigen::Vector2d nearest_at = at;
  for (size_t c = 0; c < prob.size(); ++c) {
    const Eigen::Vector2d q = models::cell_center(bev, center, static_cast<int64_t>(c));
    const double d = (q - at).norm();
    if (d > kNear) continue;
    if (d <= gate) m.peak = std::max(m.peak, static_cast<double>(prob[c]));
    if (prob[c] >= static_cast<float>(threshold) && d < m.nearest) m.nearest = d, nearest_at = q;
  }
  const Eigen::Vector2d v = t.velocity.head<2>();
  if (v.norm() > 0) m.offset = (nearest_at - at).dot(v.normalized());
  return m;
}

// A miss into --peaks' counts.
void count_peak(const NearMover& m, double threshold, double gate, EvalCounts& n) {
  size_t bin = 0;
  while (bin < kPeakEdges.size() && m.peak >= kPeakEdges[bin]) ++bin;
  if (bin == kPeakEdges.size() && m.peak >= threshold) ++bin;
  ++n.peak_bins[bin];
  if (m.nearest > gate && m.nearest < kNear) {
    ++n.displaced;
    n.offsets.push_back(m.offset);
  }
}

// One sequence: storm-ng and GridNet side by side on its frames (the first `skip` frames are the
// maps' warm-up and are not counted).
void evaluate_sequence(const fs::path& dir, models::GridNet& net, double threshold, int min_cells,
                       double gate, uint64_t skip, bool peaks, bool frames, EvalCounts& n) {
  SourceInfo info;
  auto src = recorded_source(dir, info);
  if (!src->has_truth()) throw InputError(fmt::format("{}: no truth.csv: not a dataset sequence", dir.string()));
  models::Sequence seq = models::load_sequence(dir, net.config().bev, false);
  auto ng = detector::make_detector("storm-ng");
  net.reset_cache();
  const auto& bev = net.config().bev;
  const auto mask = models::radius_mask(bev);
  for (uint64_t k = 0; k < src->frames(); ++k) {
    const SourceFrame f = src->get(k);
    const auto tracks = ng->process(f.frame);
    Eigen::Vector2d center;
    const auto prob = net.infer(detector::gridnet_input(f.frame), center);
    if (k < skip || prob.empty()) continue;
    ++n.scans;
    const auto& target = seq.targets[static_cast<size_t>(k)];
    for (size_t c = 0; c < prob.size(); ++c) {
      if (!mask[c]) continue;
      const bool p = prob[c] >= static_cast<float>(threshold), y = target[c] != 0;
      n.tp += p && y;
      n.fp += p && !y;
      n.fn += !p && y;
    }
    const auto blobs = models::dynamic_cells_to_detections(bev, center, prob, static_cast<float>(threshold), min_cells);
    std::vector<const TruthObject*> moving;
    for (const auto& t : f.truth)
      if (t.velocity.norm() > 0.2 && xy_dist(t.center, center) <= bev.radius) moving.push_back(&t);
    n.blobs += blobs.size();
    for (const auto& b : blobs) {
      bool near = false, any = false;
      for (const auto* t : moving) near = near || xy_dist(t->center, b) <= gate;
      for (const auto& t : f.truth) any = any || xy_dist(t.center, b) <= 1.0;
      n.false_blobs += !near;
      n.far_blobs += !near && !any;
    }
    for (const auto* t : moving) {
      if (t->returns == 0) continue;  // hidden: nobody's miss
      ++n.visible;
      bool hit = false, rec = false;
      for (const auto& tr : tracks) hit = hit || xy_dist(t->center, tr.position.head<2>()) <= gate;
      for (const auto& b : blobs) rec = rec || xy_dist(t->center, b) <= gate;
      const NearMover near = peaks || frames ? near_mover(bev, center, prob, *t, threshold, gate) : NearMover{};
      const double peak = near.peak;
      if (frames)
        n.rows += fmt::format("{},{},{:.6f},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{:.3f},{}\n", dir.filename().string(), k,
                              f.frame.stamp, t->id, t->kind, t->center.x(), t->center.y(), t->center.z(),
                              t->velocity.norm(), t->returns, hit ? 1 : 0, peak, rec ? 1 : 0);
      if (hit) {
        ++n.ng_hit;
        continue;
      }
      ++n.ng_missed;
      n.recovered += rec;
      if (t->returns < kFewReturns) ++n.few_missed, n.few_recovered += rec;
      if (peaks) count_peak(near, threshold, gate, n);
    }
  }
}

double ratio(size_t a, size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }

// --peaks: where GridNet's answer stands at storm-ng's misses, per split (and sequence).
void peak_table(const std::string& split, std::vector<std::pair<std::string, EvalCounts>>& each, EvalCounts& all,
                double threshold, bool per_sequence) {
  fmt::print("  storm-ng's misses by GridNet's highest cell within the gate; displaced: a cell at {} within 1.5 m, "
             "none within the gate\n", threshold);
  fmt::print("  {:<22} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>10} {:>14}\n", "", "misses", "<0.1", "0.1-0.3",
             "0.3-0.5", "0.5-thr", ">=thr", "displaced", "offset median");
  const auto line = [](const std::string& what, EvalCounts& n) {
    std::string median = "-";
    if (!n.offsets.empty()) {
      auto mid = n.offsets.begin() + static_cast<std::ptrdiff_t>(n.offsets.size() / 2);
      std::nth_element(n.offsets.begin(), mid, n.offsets.end());
      median = fmt::format("{:+.2f} m", *mid);
    }
    fmt::print("  {:<22} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>10} {:>14}\n", what.substr(0, 22), n.ng_missed,
               n.peak_bins[0], n.peak_bins[1], n.peak_bins[2], n.peak_bins[3], n.peak_bins[4], n.displaced, median);
  };
  if (per_sequence)
    for (auto& [name, one] : each) line(name, one);
  line(split, all);
}

}  // namespace

// storm evaluate's options and help.
static VerbOptions evaluate_verb_options() {
  VerbOptions opts(
      "storm evaluate",
      "GridNet where it matters, on a dataset of storm dataset: per split, cell precision / recall /\n"
      "IoU against the targets, blobs and false blobs per scan (a blob: a component of --min-cells\n"
      "cells at --threshold; false: no moving actor's centre within --gate), and of the visible\n"
      "movers storm-ng misses (no track within --gate), the share a GridNet blob within --gate\n"
      "would recover. far/s: false blobs more than 1 m from every actor, moving or not. The last two\n"
      "columns: the misses seen by fewer than 10 returns, and how many of them a blob recovers.\n"
      "Choose thresholds on val; report test.\n\n"
      "example:\n  storm evaluate data/gridnet --model models/gridnet.pt --splits val,test\n");
  auto add = opts.add();
  add("model", "model file", cxxopts::value<std::string>()->default_value("models/gridnet.pt"));
  add("splits", "comma-separated splits", cxxopts::value<std::string>()->default_value("val,test"));
  add("threshold", "cell probability", cxxopts::value<double>()->default_value("0.5"));
  add("min-cells", "cells of a blob", cxxopts::value<int>()->default_value("1"));
  add("gate", "m, xy: a blob or track this near a mover's centre is on it", cxxopts::value<double>()->default_value("0.5"));
  add("skip", "first frames of each sequence left out (the maps' warm-up)", cxxopts::value<uint64_t>()->default_value("20"));
  add("threads", "LibTorch threads", cxxopts::value<int>()->default_value("1"));
  add("z-min", "m above the floor: the lowest point the network takes (default: the model's band; storm's "
      "gridnet.z_min is 0.1)", cxxopts::value<double>());
  add("per-sequence", "a row per sequence too");
  add("peaks", "a second table: storm-ng's misses by GridNet's highest cell within --gate, and the\n"
      "misses with a cell at --threshold within 1.5 m but outside the gate (displaced), with the\n"
      "median offset of that cell along the mover's motion (< 0: behind it)");
  add("frames", "write a CSV here: per scan and visible mover, storm-ng's hit (a track within --gate), "
      "GridNet's\nhighest cell within the gate and whether a blob is within it",
      cxxopts::value<std::string>());
  add("quiet", "no progress bar");
  add("dataset", "dataset folder", cxxopts::value<std::vector<std::string>>());
  opts.positional("dataset", "DATASET");
  return opts;
}

int cmd_evaluate(int argc, char** argv) {
  VerbOptions opts = evaluate_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const fs::path dataset = one_positional(r, "dataset", "name one dataset folder (storm dataset writes one)");
  const double threshold = r["threshold"].as<double>(), gate = r["gate"].as<double>();
  const int min_cells = r["min-cells"].as<int>();
  if (!(threshold > 0 && threshold < 1)) throw UsageError(fmt::format("--threshold {}: allowed (0, 1)", threshold));
  if (!(gate > 0 && gate <= 5)) throw UsageError(fmt::format("--gate {}: allowed (0, 5] m", gate));
  if (min_cells < 1 || min_cells > 1000) throw UsageError(fmt::format("--min-cells {}: allowed 1 .. 1000", min_cells));
  models::set_torch_threads(r["threads"].as<int>());
  models::GridNet net = models::GridNet::load(detector::model_path(r["model"].as<std::string>()));
  if (const auto z = z_min_flag(r)) net.set_z_min(*z);
  const std::vector<std::string> splits = split_list(r["splits"].as<std::string>());
  fmt::print("storm evaluate {} on {}: threshold {}, blobs of >= {} cells, gate {} m\n",
             r["model"].as<std::string>(), dataset.string(), threshold, min_cells, gate);
  const bool per_sequence = r.count("per-sequence") > 0, peaks = r.count("peaks") > 0, frames = r.count("frames") > 0;
  std::string csv = "sequence,frame,stamp,truth_id,kind,x,y,z,speed,returns,ng_hit,peak,blob\n";
  const auto row = [](const std::string& what, const EvalCounts& n) {
    fmt::print(
        "{:<24} {:>6} {:>6.3f} {:>6.3f} {:>6.3f} {:>8.2f} {:>8.2f} {:>6.2f} {:>8} {:>8} {:>5} {:>4.0f}% {:>6} {:>5}\n",
        what.substr(0, 24), n.scans, ratio(n.tp, n.tp + n.fp + n.fn), ratio(n.tp, n.tp + n.fp),
        ratio(n.tp, n.tp + n.fn), ratio(n.blobs, n.scans), ratio(n.false_blobs, n.scans), ratio(n.far_blobs, n.scans),
        n.visible, n.ng_missed, n.recovered, 100 * ratio(n.recovered, n.ng_missed), n.few_missed, n.few_recovered);
  };
  fmt::print("{:<24} {:>6} {:>6} {:>6} {:>6} {:>8} {:>8} {:>6} {:>8} {:>8} {:>10} {:>12}\n", "split", "scans", "IoU",
             "P", "R", "blobs/s", "false/s", "far/s", "visible", "ng miss", "recovered", "<10 returns");
  for (const auto& split : splits) {
    const auto seqs = models::list_sequences(dataset / split);
    if (seqs.empty()) throw InputError(fmt::format("{}: no complete sequences", (dataset / split).string()));
    EvalCounts n;
    Progress bar(split, seqs.size(), !r.count("quiet"));
    std::vector<std::pair<std::string, EvalCounts>> each;
    for (const auto& dir : seqs) {
      EvalCounts one;
      evaluate_sequence(dir, net, threshold, min_cells, gate, r["skip"].as<uint64_t>(), peaks, frames, one);
      n += one;
      each.emplace_back(dir.filename().string(), one);
      bar.advance();
    }
    bar.finish();
    if (per_sequence)
      for (const auto& [name, one] : each) row("  " + name, one);
    row(split, n);
    if (peaks) peak_table(split, each, n, threshold, per_sequence);
    csv += n.rows;
  }
  if (frames) {
    const fs::path out = r["frames"].as<std::string>();
    common::write_file_atomic(out, csv);
    fmt::print("per scan and mover: {}\n", out.string());
  }
  return 0;
}

}  // namespace storm::cli
