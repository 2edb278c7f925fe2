#include "models/train.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "models/dataset.hpp"
#include "models/model_file.hpp"

namespace storm::models {

namespace fs = std::filesystem;

namespace {

struct Loaded {
  std::vector<Sequence> seqs;
  std::vector<std::pair<size_t, size_t>> samples;  // (sequence, scan)
};

Loaded load_split(const fs::path& dir, const GridNetConfig& c) {
  Loaded l;
  for (const auto& p : list_sequences(dir)) l.seqs.push_back(load_sequence(p, c.bev, false));
  for (size_t s = 0; s < l.seqs.size(); ++s)
    for (size_t k = static_cast<size_t>(c.history - 1); k < l.seqs[s].scans.size(); ++k)
      l.samples.emplace_back(s, k);
  return l;
}

// TrainOptions::thin_movers on one sample's window, its labels read from the dataset.
std::vector<Eigen::Vector3d> thin_actors(const Loaded& l, size_t s, const std::vector<size_t>& scans,
                                         std::vector<ScanInput>& window, std::mt19937_64& rng) {
  std::vector<std::vector<uint32_t>> labels;
  for (size_t w = 0; w < scans.size(); ++w) {
    labels.push_back(read_labels(l.seqs[s], scans[w]));
    if (labels.back().size() != window[w].points.size())
      throw DatasetError(fmt::format("{}: scan {} has {} labels for {} points", l.seqs[s].dir.string(), scans[w],
                                     labels.back().size(), window[w].points.size()));
  }
  return thin_actor_returns(window, labels, rng);
}

// The samples `which` as a batch. With options (training), their small-mover weights and, when
// thin_movers is on, thinned movers drawn from `draw_seed`.
Batch batch_of(const GridNetConfig& c, const Loaded& l, const std::vector<std::pair<size_t, size_t>>& which,
               const TrainOptions* weights = nullptr, uint64_t draw_seed = 0) {
  std::vector<std::vector<Pillars>> pil(which.size());
  std::vector<std::vector<Eigen::Vector3d>> vel(which.size());
  std::vector<std::vector<uint8_t>> targets;
  for (size_t i = 0; i < which.size(); ++i) {
    // The sample's window of T scans (stride apart) with their points, read from disk (scan 0
    // repeated before the start, as make_sample does).
    const auto& [s, k] = which[i];
    std::vector<ScanInput> window;
    std::vector<size_t> scans;
    for (int t = c.history - 1; t >= 0; --t) {
      const size_t j = history_scan(k, t, c.stride);
      scans.push_back(j);
      window.push_back(l.seqs[s].scans[j]);
      window.back().points = read_points(l.seqs[s], j);
    }
    targets.push_back(l.seqs[s].targets[k]);
    std::mt19937_64 rng(draw_seed + 0x9E3779B97F4A7C15ull * (i + 1));
    if (weights && weights->thin_movers > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < weights->thin_movers) {
      const ScanInput& now = window.back();
      const auto kept = thin_actors(l, s, scans, window, rng);
      const auto seen = visible_target_grid(c.bev, grid_center(c.bev, now.T_world_sensor.translation()),
                                            now.T_world_sensor.translation(), kept);
      for (size_t cell = 0; cell < seen.size(); ++cell) targets.back()[cell] &= seen[cell];
    }
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    if (weights && weights->shift_grid > 0) {
      const int reach = static_cast<int>(std::floor(weights->shift_grid / c.bev.resolution + 1e-9));
      std::uniform_int_distribution<int> cells(-reach, reach);
      const int dx = cells(rng), dy = cells(rng);
      targets.back() = shift_target(targets.back(), c.bev.cells, dx, dy);
      shift = Eigen::Vector2d(dx, dy) * c.bev.resolution;
    }
    make_sample(c.bev, window, window.size() - 1, c.history, pil[i], vel[i], c.aligned == 1, 1, shift);
  }
  Batch b = make_batch(c.bev, pil, vel);
  b.target.clear();
  for (const auto& t : targets) {
    b.target.insert(b.target.end(), t.begin(), t.end());
    if (weights && weights->small_cells > 1) {
      const auto w = small_mover_weights(c.bev, t, weights->small_cells, weights->small_weight);
      b.weight.insert(b.weight.end(), w.begin(), w.end());
    }
  }
  return b;
}

CellScores score(const GridNetConfig& c, GridNet& model, const Loaded& l, int batch) {
  const auto mask = radius_mask(c.bev);
  CellScores s;
  for (size_t a = 0; a < l.samples.size(); a += static_cast<size_t>(batch)) {
    std::vector<std::pair<size_t, size_t>> which(
        l.samples.begin() + static_cast<std::ptrdiff_t>(a),
        l.samples.begin() +
            static_cast<std::ptrdiff_t>(std::min(l.samples.size(), a + static_cast<size_t>(batch))));
    const Batch b = batch_of(c, l, which);
    const auto pred = model.predict(b);
    for (size_t i = 0; i < which.size(); ++i) {
      const auto& t = l.seqs[which[i].first].targets[which[i].second];
      for (size_t cell = 0; cell < t.size(); ++cell) {
        if (!mask[cell]) continue;
        const bool p = pred[i][cell] >= 0.5f, y = t[cell] != 0;
        s.tp += p && y;
        s.fp += p && !y;
        s.fn += !p && y;
      }
    }
  }
  const double tp = static_cast<double>(s.tp);
  if (s.tp + s.fp) s.precision = tp / static_cast<double>(s.tp + s.fp);
  if (s.tp + s.fn) s.recall = tp / static_cast<double>(s.tp + s.fn);
  if (s.tp + s.fp + s.fn) s.iou = tp / static_cast<double>(s.tp + s.fp + s.fn);
  return s;
}

// The network a run starts from: a checkpoint to resume (with the epochs it has done and its best
// validation IoU), else the model to fine-tune (--init), else random weights.
GridNet starting_model(const TrainOptions& o, const GridNetConfig& config, const std::string& ckpt, int& first_epoch,
                       double& best_iou) {
  if (o.resume && fs::exists(ckpt)) {
    GridNet model = GridNet::load(ckpt);
    std::istringstream card(model.card());
    // The checkpoint's card: "<epochs done> <best IoU> [<small cells> <small weight> [<thin movers>
    // [<shift grid>]]]".
    int small_cells = 0;
    double small_weight = 1, thin = 0, shift = 0;
    card >> first_epoch >> best_iou >> small_cells >> small_weight >> thin >> shift;
    const bool same_loss = (small_cells > 1 ? small_cells : 0) == (o.small_cells > 1 ? o.small_cells : 0) &&
                           (o.small_cells <= 1 || small_weight == o.small_weight) && thin == o.thin_movers &&
                           shift == o.shift_grid;
    if (config_string(model.config()) != config_string(config) || !same_loss)
      throw ModelError(fmt::format(
          "{}: a checkpoint of another network or loss ({}; small movers {} cells, weight {}; thinned movers "
          "{}; grids shifted {} m): resume with the flags it was started with",
          ckpt, config_string(model.config()), small_cells, small_weight, thin, shift));
    return model;
  }
  if (!o.init.empty()) {  // fine-tuning: the weights of a trained model, a fresh optimizer
    GridNet model = GridNet::load(o.init);
    GridNetConfig same = model.config();
    same.bev.z_min = config.bev.z_min;  // the points' lowest z is an input filter (--z-min), not the network
    if (config_string(same) != config_string(config))
      throw ModelError(fmt::format("{}: a network of {}, where this run's flags make {}: start from a model of the "
                                   "same network (its stride, free-space and alignment flags)",
                                   o.init, config_string(model.config()), config_string(config)));
    model.set_z_min(config.bev.z_min);
    return model;
  }
  return GridNet(config, o.seed);
}

}  // namespace

std::vector<uint8_t> shift_target(const std::vector<uint8_t>& grid, int cells, int dx, int dy) {
  std::vector<uint8_t> out(grid.size(), 0);
  for (int row = 0; row < cells; ++row)
    for (int col = 0; col < cells; ++col) {
      const int r = row + dy, k = col + dx;
      if (r >= 0 && k >= 0 && r < cells && k < cells)
        out[static_cast<size_t>(row) * static_cast<size_t>(cells) + static_cast<size_t>(col)] =
            grid[static_cast<size_t>(r) * static_cast<size_t>(cells) + static_cast<size_t>(k)];
    }
  return out;
}

std::vector<Eigen::Vector3d> thin_actor_returns(std::vector<ScanInput>& window,
                                                const std::vector<std::vector<uint32_t>>& labels, std::mt19937_64& rng) {
  constexpr uint32_t kActorClass = 251;  // SemanticKITTI's moving class: an actor's return (dataset labels)
  std::map<uint32_t, double> keep;       // actor id -> its share, drawn in id order
  for (const auto& scan : labels)
    for (const uint32_t lab : scan)
      if ((lab & 0xFFFFu) == kActorClass) keep.emplace(lab >> 16, 0.0);
  std::uniform_real_distribution<double> share(kThinKeepMin, kThinKeepMax), draw(0.0, 1.0);
  for (auto& [id, u] : keep) u = share(rng);
  std::vector<Eigen::Vector3d> last;
  for (size_t w = 0; w < window.size(); ++w) {
    auto& pts = window[w].points;
    size_t n = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const uint32_t lab = labels[w][i];
      const bool actor = (lab & 0xFFFFu) == kActorClass;
      if (actor && draw(rng) >= keep[lab >> 16]) continue;
      if (actor && w + 1 == window.size())
        last.push_back(window[w].T_world_sensor * Eigen::Vector3d(pts[i][0], pts[i][1], pts[i][2]));
      pts[n++] = pts[i];
    }
    pts.resize(n);
  }
  return last;
}

CellScores evaluate_gridnet(GridNet& model, const std::string& split_dir, int batch) {
  return score(model.config(), model, load_split(split_dir, model.config()), batch);
}

TrainReport train_gridnet(const std::string& dataset, const std::string& out, const TrainOptions& o,
                          const GridNetConfig& config) {
  set_torch_threads(o.threads);
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path root(dataset);
  if (!fs::is_directory(root / "train"))
    throw DatasetError(fmt::format("{}: no train/ folder: not a dataset of storm dataset", dataset));
  const Loaded train = load_split(root / "train", config);
  const Loaded val = load_split(root / "val", config);
  if (train.samples.empty())
    throw DatasetError(fmt::format("{}/train: no complete sequences", dataset));
  TrainReport rep;
  int first_epoch = 0;
  double best_iou = -1;
  const std::string ckpt = out + ".ckpt";
  GridNet model = starting_model(o, config, ckpt, first_epoch, best_iou);
  rep.parameters = model.parameters();
  std::mt19937_64 rng(o.seed);
  size_t seen = 0;
  double train_s = 0;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    std::vector<size_t> order(train.samples.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);  // drawn for skipped epochs too: resume stays exact
    if (epoch < first_epoch) continue;
    const auto e0 = std::chrono::steady_clock::now();
    const int steps = static_cast<int>(order.size() / static_cast<size_t>(o.batch));
    double sum = 0;
    for (int st = 0; st < steps; ++st) {
      std::vector<std::pair<size_t, size_t>> which;
      for (int i = 0; i < o.batch; ++i)
        which.push_back(train.samples[order[static_cast<size_t>(st * o.batch + i)]]);
      const double lr = o.learning_rate * (epoch + 1 == o.epochs ? 0.3 : 1.0);  // a cooler last epoch
      const uint64_t draw_seed = o.seed * 1000003ull + static_cast<uint64_t>(epoch) * 100000007ull +
                                 static_cast<uint64_t>(st) * 8191ull;
      const TrainStats ts = model.train_step(batch_of(config, train, which, &o, draw_seed), lr);
      sum += ts.loss;
      seen += which.size();
      if (o.progress) o.progress(st + 1, steps, sum / (st + 1));
    }
    train_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - e0).count();
    const CellScores v = val.samples.empty() ? CellScores{} : score(config, model, val, o.batch);
    rep.epochs_run = epoch + 1;
    if (v.iou > best_iou) {
      best_iou = v.iou;
      rep.best_epoch = epoch + 1;
      rep.best_val = v;
      model.save(out, fmt::format("epoch {} of {}; val IoU {:.4f} precision {:.4f} recall {:.4f}{}", epoch + 1,
                                  o.epochs, v.iou, v.precision, v.recall,
                                  o.small_cells > 1 ? fmt::format("; small movers {} cells, weight <= {}",
                                                                  o.small_cells, o.small_weight)
                                                    : "") +
                                     (o.thin_movers > 0 ? fmt::format("; thinned movers in {} of the samples", o.thin_movers) : "") +
                                     (o.shift_grid > 0 ? fmt::format("; grids shifted up to {} m", o.shift_grid) : "") +
                                     (o.init.empty() ? "" : fmt::format("; from {}", fs::path(o.init).filename().string())));
    }
    model.save(ckpt, fmt::format("{} {} {} {} {} {}", epoch + 1, best_iou, o.small_cells, o.small_weight, o.thin_movers,
                                 o.shift_grid),
               true);
    if (o.log)
      o.log(fmt::format("epoch {}/{}: train loss {:.4f}; val IoU {:.3f} precision {:.3f} recall {:.3f}{}",
                        epoch + 1, o.epochs, sum / std::max(1, steps), v.iou, v.precision, v.recall,
                        rep.best_epoch == epoch + 1 ? " (best, saved)" : ""));
    if (o.max_minutes > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > 60 * o.max_minutes)
      break;
  }
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.samples_per_s = train_s > 0 ? static_cast<double>(seen) / train_s : 0;
  return rep;
}

}  // namespace storm::models
