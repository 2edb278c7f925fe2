#pragma once
// GridNet (paper, Sec. III-B), behind an interface free of LibTorch headers: a PointPillars pillar
// feature net (a 1x1 convolution over [scans, 9, points, pillars], max over points) scattered to
// the BEV grid, a 2D conv encoder per scan, an MLP embedding of the body velocity, an LSTM over the
// last T = 3 scans, and a 2D conv decoder to one dynamic logit per cell. The LSTM is convolutional
// by default (`temporal` 1: its state is a 28 x 28 map, so it can say where, not only whether);
// `temporal` 0 is the first shipped model's flat 256-wide LSTM. Differs from the paper: the
// decoder also takes skips from every scan's encoder and, at full resolution, every scan's
// pillar canvas (the scans are ego-aligned, so their differences show motion where it is).
// With `free_space` 1 (bev.hpp) each scan's canvas has one more channel, the free space its rays
// cross at body height.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "models/bev.hpp"

namespace storm::models {

struct GridNetConfig {
  BevConfig bev;
  int temporal = 1;       // 1: convolutional LSTM (the default); 0: the flat LSTM of the first model
  int history = 3;        // T scans
  int stride = 1;         // scans between two of the T (1: the last T scans; 3: k, k-3, k-6, 0.6 s)
  int pfn_channels = 16;  // C
  int latent_channels = 16;    // temporal 0 only: the flat latent's channels at 1/8 resolution
  int velocity_features = 16;
  int lstm_hidden = 32;   // temporal 1: the state's channels at 1/4 resolution; 0: the LSTM's width
  int width = 32;  // encoder/decoder channels: W, 2W at 1/2 and 1/4 resolution, W and W/2 back up
  // 1: every scan of the history is pillarised into the current scan's grid (ego-aligned, the
  // default); 0: each into a grid centred on its own sensor position, axes still world-aligned
  // (the sensor's translation is left to the velocity MLP, as the paper's input leaves it).
  int aligned = 1;
  void validate() const;
};

/// A model file that cannot be used: missing, truncated, another format, or shapes that do not
/// match. The message names the file and what is wrong.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A batch of samples, each T scans pillarised into the last scan's grid.
struct Batch {
  int batch = 0, history = 0, max_points = 0, pillars = 0;  // pillars: padded to the largest scan
  std::vector<float> features;                              // [B*T][9][N][P]
  std::vector<float> mask;                                  // [B*T][N][P]
  std::vector<int64_t> cells;                               // [B*T][P], cells^2 for padding
  std::vector<float> velocity;                              // [B*T][3]
  std::vector<float> free;  // [B*T][cells^2]: each scan's free_space_grid (free_space 1 only; else empty)
  std::vector<float> target;                                // [B][cells^2] (training only)
  std::vector<float> weight;  // [B][cells^2] per-cell BCE weights (training only; empty: all 1)
};
/// Packs samples (each a list of T Pillars and T velocities) into a batch.
Batch make_batch(const BevConfig& c, const std::vector<std::vector<Pillars>>& samples,
                 const std::vector<std::vector<Eigen::Vector3d>>& velocities);

struct TrainStats {
  double loss = 0, bce = 0, dice = 0;
};

/// A model file's bytes, what GridNet::save writes: a four-line header (format, the configuration
/// text, the archive's size, the SHA-256 of configuration and archive), then the archive. Tests and
/// the model fuzzer build damaged files with it.
std::string model_file(const std::string& config_text, std::string_view archive);

class GridNet {
 public:
  /// A new network with weights drawn from `seed`.
  GridNet(const GridNetConfig& config, uint64_t seed);
  ~GridNet();
  GridNet(GridNet&&) noexcept;
  GridNet& operator=(GridNet&&) noexcept;
  /// Loads a model file written by save(); throws ModelError.
  static GridNet load(const std::string& path);
  /// Writes the weights and the configuration (and `card`, free text) through a temporary name;
  /// `with_optimizer` adds Adam's state (training checkpoints: a resumed run continues exactly).
  void save(const std::string& path, const std::string& card = "", bool with_optimizer = false) const;
  /// The LibTorch archive of the weights (and `card`, and Adam's state): the part of the model
  /// file after the header (model_file).
  [[nodiscard]] std::string archive(const std::string& card = "", bool with_optimizer = false) const;

  [[nodiscard]] const GridNetConfig& config() const;
  [[nodiscard]] int64_t parameters() const;
  [[nodiscard]] const std::string& card() const;
  /// Sets the lowest height above the floor of the points the network takes (BevConfig::z_min): an input filter,
  /// not the network's shape, so a fine-tune (storm train --init --z-min) may change it. Throws
  /// std::invalid_argument unless it lies a cell or more under z_max.
  void set_z_min(double z_min);
  /// Sets the world z of the floor (BevConfig::floor) for the recording the network will see.
  void set_floor(double floor);

  /// Dynamic probability per cell for each sample of the batch: [B][cells^2].
  std::vector<std::vector<float>> predict(const Batch& batch);
  /// Loss (paper: 0.7 BCE with positive weight + 0.3 (1 - Dice), cells outside the radius
  /// ignored; the BCE of each cell times the batch's `weight` where it has one) on a batch with
  /// targets.
  TrainStats loss(const Batch& batch);
  /// One Adam step on the batch.
  TrainStats train_step(const Batch& batch, double learning_rate);

  /// Inference with a cache: the encodings of the kept scans are reused while the grid centre
  /// (the sensor position snapped to the cell lattice) stays put, so a new scan costs one encoder
  /// pass and T LSTM steps; when it moved, only the T scans used are re-encoded in the new grid.
  /// Returns the probabilities for the newest scan's grid (empty until the history is full) and
  /// its centre.
  std::vector<float> infer(const ScanInput& scan, Eigen::Vector2d& center);
  /// Work for the time between scans, after infer has given its answer: the kept scans the next
  /// infer will use are re-encoded now in the grid it will most likely use (the sensor's position
  /// one scan ahead at its last scan-to-scan displacement), so that a sensor crossing a cell costs
  /// the next scan one encoder pass, not T. Changes no output: infer re-encodes whatever is not in
  /// its grid. With the convolutional LSTM it also runs the LSTM's steps over those T - 1 older
  /// scans, so that the answer runs one step and the decoder (the same calls on the same inputs: the
  /// same bytes). Returns how many scans it encoded.
  int prepare();
  /// Encoder passes the last infer ran (1, or more when kept scans were re-encoded in a moved grid).
  [[nodiscard]] int last_encoded() const;
  /// Whether the last infer ran the LSTM over the older scans itself (no prepare had foreseen its
  /// grid), rather than taking prepare's.
  [[nodiscard]] bool last_recurred() const;
  void reset_cache();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  explicit GridNet(std::unique_ptr<Impl> impl);
};

/// The BEV loss on plain arrays (for tests): logits and targets [cells^2], mask 1 = counted.
double bev_loss(const std::vector<float>& logits, const std::vector<float>& target,
                const std::vector<uint8_t>& mask, double pos_weight, double w_bce = 0.7, double w_dice = 0.3);

/// LibTorch's intra-op threads for this process.
void set_torch_threads(int threads);

/// A model file's configuration (its header, checked as GridNet::load checks it), without loading
/// its weights; throws ModelError naming the file.
GridNetConfig model_config(const std::string& path);

/// The BLAS and threads LibTorch uses (at::show_config()), for logs.
std::string torch_config();

}  // namespace storm::models
