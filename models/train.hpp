#pragma once
// Training GridNet on a dataset written by `storm dataset` (DATASET/train, DATASET/val): Adam on the
// paper's loss, validation every epoch (cell IoU, precision, recall at 0.5), the best checkpoint
// kept, resumable from the last finished epoch, deterministic for a seed and thread count.
#include <cstdint>
#include <functional>
#include <random>
#include <vector>
#include <string>

#include "models/gridnet.hpp"

namespace storm::models {

struct TrainOptions {
  int epochs = 8;
  int batch = 8;
  double learning_rate = 1e-3;
  uint64_t seed = 1;
  int threads = 2;
  bool resume = false;                             // continue from <out>.ckpt
  std::string init;                                // start from this model's weights (fine-tuning; its network
                                                   // must be the one the flags make); a checkpoint to resume wins
  double max_minutes = 0;                          // > 0: stop after the epoch that passes it
  // Movers with few returns weigh more (models::small_mover_weights): a target cell of a component
  // of n cells weighs clamp(small_cells / n, 1, small_weight). small_cells 0: the paper's loss.
  int small_cells = 0;
  double small_weight = 1;
  // Sparse movers: in this share of the training samples every actor keeps only a random 5-40 % of
  // its returns, in each scan of the window, and the target keeps the cells that still hold one (a
  // person far away, mostly hidden, or in dark clothes; drawn per epoch and sample from the seed, so
  // a resumed run draws the same). 0: off. Validation is never thinned.
  double thin_movers = 0;
  // Shifted grids: every training sample's grid is centred up to this far (m, whole cells, uniform
  // per axis, drawn like thin_movers) from its sensor instead of on it, its target moved with it.
  // The points' features carry their position in the grid (PointPillars' x, y), so a network
  // trained on sensor-centred grids can learn a prior on range (the quadcopter beyond 4 m,
  // models/README.md); shifted grids make that prior unlearnable. Inference stays sensor-centred.
  // 0: off. Validation is never shifted.
  double shift_grid = 0;
  std::function<void(const std::string&)> log;     // one line per epoch
  std::function<void(int, int, double)> progress;  // step, steps of the epoch, loss
};

struct CellScores {
  double iou = 0, precision = 0, recall = 0;
  size_t tp = 0, fp = 0, fn = 0;
};

struct TrainReport {
  int epochs_run = 0, best_epoch = 0;
  CellScores best_val;
  double wall_s = 0, samples_per_s = 0;
  int64_t parameters = 0;
};

/// Trains and writes the best model to `out` (and <out>.ckpt after every epoch, for --resume).
TrainReport train_gridnet(const std::string& dataset, const std::string& out, const TrainOptions& options,
                          const GridNetConfig& config = {});

/// TrainOptions::thin_movers on one sample's window of scans (`labels`: each scan's dataset labels,
/// read_labels): every actor (class 251, its id in the high 16 bits) keeps a share drawn from
/// kThinKeepMin .. kThinKeepMax of its returns, one draw per return, in every scan; other points stay.
/// Returns the kept actor returns of the last scan, world frame (by its pose), for its target.
inline constexpr double kThinKeepMin = 0.05, kThinKeepMax = 0.4;
std::vector<Eigen::Vector3d> thin_actor_returns(std::vector<ScanInput>& window,
                                                const std::vector<std::vector<uint32_t>>& labels, std::mt19937_64& rng);

/// A target grid (cells x cells, row-major) as seen from a grid whose centre is `dx`, `dy` cells
/// further along x, y: cell (row, col) takes the old (row + dy, col + dx), 0 beyond the old grid.
inline constexpr double kShiftGridMax = 5.0;  // m: --shift-grid's largest value
std::vector<uint8_t> shift_target(const std::vector<uint8_t>& grid, int cells, int dx, int dy);

/// Cell scores of `model` on every sample of the sequences under `split_dir`, threshold 0.5.
CellScores evaluate_gridnet(GridNet& model, const std::string& split_dir, int batch = 8);

}  // namespace storm::models
