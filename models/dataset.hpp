#pragma once
// GridNet's training data on disk: sequences in the SemanticKITTI-MOS layout that `storm dataset`
// writes (velodyne/*.bin, labels/*.label, poses.txt, times.txt, calib.txt, odometry.csv,
// truth.csv) plus bev/NNNNNN.bin: the target grid (uint8, cells x cells, row-major, 1 = a moving
// actor's column) of each scan, in the grid centred on that scan's snapped sensor position.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/bev.hpp"

namespace storm::models {

/// Training data that cannot be used (missing, damaged or of another grid): the message names the
/// file (and line) and what is wrong. The CLI exits 2.
struct DatasetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Sequence {
  std::string name;
  std::filesystem::path dir;
  std::vector<ScanInput> scans;               // without points when loaded with points = false
  std::vector<std::vector<uint8_t>> targets;  // per scan, cells^2
};

/// Reads one complete sequence (poses.txt marks it complete). Throws DatasetError naming
/// the file on anything missing or inconsistent. With `points` false the scans' points stay on
/// disk (30,000 training scans are 10 GB of points): read_points fetches them per sample.
Sequence load_sequence(const std::filesystem::path& dir, const BevConfig& config, bool points = true);
/// Scan k's points (velodyne/NNNNNN.bin, intensity scaled back to 0..255).
std::vector<std::array<float, 4>> read_points(const Sequence& s, size_t k);
/// Scan k's point labels (labels/NNNNNN.label): SemanticKITTI's class in the low 16 bits (251
/// an actor's return), the actor's id in the high 16 bits.
std::vector<uint32_t> read_labels(const Sequence& s, size_t k);
/// The complete sequences under `split_dir` (sub-folders with poses.txt), in name order.
std::vector<std::filesystem::path> list_sequences(const std::filesystem::path& split_dir);

/// The scan of a sample's history: t scans of `stride` back from scan k (0 before the start).
inline size_t history_scan(size_t k, int t, int stride) {
  const size_t back = static_cast<size_t>(t) * static_cast<size_t>(stride);
  return k >= back ? k - back : 0;
}

/// Sample k of a scan sequence: scans k-(T-1)s .. k-s, k (stride s; scan 0 repeated before the
/// start) pillarised into scan k's grid (`aligned`), or each into the grid centred on its own
/// sensor position. `shift` moves every grid's centre by that much (whole cells: training's
/// TrainOptions::shift_grid), so that the points' grid coordinates stop telling their range.
void make_sample(const BevConfig& c, const std::vector<ScanInput>& scans, size_t k, int history,
                 std::vector<Pillars>& pillars, std::vector<Eigen::Vector3d>& velocities, bool aligned = true,
                 int stride = 1, const Eigen::Vector2d& shift = Eigen::Vector2d::Zero());

/// Encodes / decodes a target grid file.
std::string encode_target(const std::vector<uint8_t>& grid);

}  // namespace storm::models
