#pragma once
// GridNet's bird's-eye view, without LibTorch: the grid (0.2 m cells, 112 x 112 around the
// current sensor position, world-aligned axes), pillarisation of a scan into PointPillars'
// augmented 9-D point features, the ground-truth target grid, and dynamic cells -> 2D detections.
//
// Ego-motion: every scan of the history is placed in the world with its own pose and then
// expressed in the *current* scan's grid (centred on the current sensor position), so a static
// wall lands on the same cells in all T scans and only moving things shift (MotionBEV's lesson:
// the network then sees motion as differences between aligned images).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace storm::models {

struct BevConfig {
  double resolution = 0.2;           // m per cell (the detector's voxel)
  int cells = 112;                   // per side: 22.4 m, covering the 11 m radius
  int max_points = 16;               // per pillar (PointPillars' N); more are dropped, deterministically
  double z_min = -0.5, z_max = 3.5;  // m, height above the floor of the points kept
  // m, world z of the floor, from which z_min, z_max, the points' z feature and the free space's
  // body height are measured. A property of the recording (0 in every simulated world; a sensor
  // 0.5 m up at a world origin: -0.5), not of the model: not in the model file (storm.gridnet.floor).
  double floor = 0.0;
  double min_range = 0.3;            // m from the sensor: its own platform
  double radius = 11.0;              // m: cells beyond are outside the loss and the output
  // 1: each scan also gives one canvas channel of the free space its rays cross at body height
  // (free_space_grid): a return where an earlier scan saw through is a mover's, however few its
  // points. 0 (the default, and every model file without the key): points only.
  int free_space = 0;
  [[nodiscard]] double half() const { return 0.5 * resolution * cells; }
};

/// One scan as GridNet takes it: points in the sensor frame, the pose, the body velocity.
struct ScanInput {
  std::vector<std::array<float, 4>> points;  // x y z intensity (0..255), sensor frame
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_body = Eigen::Vector3d::Zero();
};

/// A scan's pillars in some grid: features [9][max_points][pillars] (feature-major, as the 1x1
/// convolution wants them) and each pillar's flat cell index (row * cells + col).
struct Pillars {
  int pillars = 0;
  std::vector<float> features;  // 9 * max_points * pillars, zero where a pillar has fewer points
  std::vector<float> mask;      // max_points * pillars: 1 for a real point
  std::vector<int64_t> cells;   // pillars
  std::vector<float> free;      // cells^2: free_space_grid with the configuration's free_space 1; else empty
};

inline constexpr int kPointFeatures = 9;

/// The grid centre for a sensor position: snapped to the cell lattice, so that a sensor moving
/// less than a cell keeps its grid (and GridNet its cached encodings).
Eigen::Vector2d grid_center(const BevConfig& c, const Eigen::Vector3d& sensor_position);

/// The grid's cell of a world point, for a grid centred on `center` (world xy); -1 outside.
int64_t cell_of(const BevConfig& c, const Eigen::Vector2d& center, const Eigen::Vector2d& world_xy);
/// World xy of a cell's centre.
Eigen::Vector2d cell_center(const BevConfig& c, const Eigen::Vector2d& center, int64_t cell);

/// Pillarises `scan` into the grid centred on `center` (world xy). Features per point, as in
/// PointPillars: x, y, z in the grid frame (x, y scaled by 0.1, z by 0.5), intensity / 255, the
/// offsets from the pillar's point mean (x5) and from the pillar's centre (x5). Pillars come in
/// ascending cell order; points in scan order. With c.free_space, also the scan's free_space_grid.
Pillars pillarize(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center);
struct FreeSpaceCounts;
/// The same, the free space windowed from `counts` where they cover the grid (else walked anew).
Pillars pillarize(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center,
                  const FreeSpaceCounts* counts);

/// Heights above the floor between which a ray's crossing counts as free space: a person's body, above the floor
/// returns' own cells and below the ceiling.
inline constexpr double kFreeZLow = 0.3, kFreeZHigh = 2.0;

/// Free space at body height in the grid centred on `center`: per cell, 1 - exp(-n / 2) for the n
/// rays of `scan` (sensor to return, by the scan's pose) that cross the cell at a world z (mid-cell
/// along the ray) within kFreeZLow .. kFreeZHigh, the return's own cell excluded. Returns nearer
/// than min_range are no rays; cells^2 values, row-major.
std::vector<float> free_space_grid(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center);

/// One scan's ray crossings (free_space_grid's n) over a window of the cell lattice that every grid
/// shares (grid centres are snapped to it): counted in lattice coordinates, so the window of any
/// grid centre it covers is free_space_grid of that centre, bit for bit. GridNet's inference cache
/// counts each scan once over its own grid and a margin, and re-encodes a kept scan in a moved grid
/// without walking its 20,000 rays again.
struct FreeSpaceCounts {
  int64_t col0 = 0, row0 = 0;  // lattice index (world x / resolution, y / resolution) of the first cell
  int cols = 0, rows = 0;
  std::vector<float> n;  // rows * cols, row-major
};
/// Counts over the grid centred on `center` grown by `margin` cells on every side.
FreeSpaceCounts free_space_counts(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center,
                                  int margin);
/// The grid centred on `center`'s free space from `counts`; false (and `out` untouched) when the
/// counts do not cover that grid.
bool free_space_window(const BevConfig& c, const FreeSpaceCounts& counts, const Eigen::Vector2d& center,
                       std::vector<float>& out);

/// The target: 1 for every cell whose centre lies in the xy footprint of a moving actor's box
/// (world frame min/max), grown to at least the cell that holds the box centre.
std::vector<uint8_t> target_grid(const BevConfig& c, const Eigen::Vector2d& center,
                                 const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes);

/// The visible target: 1 for every cell that holds a return of a moving actor in this scan
/// (`returns`: those returns, world frame, as pillarize places them: by the scan's pose; the
/// points pillarize drops, outside z_min .. z_max or nearer than min_range, are dropped here too).
/// A hidden mover is no target: the network is not taught to paint people where none is seen.
std::vector<uint8_t> visible_target_grid(const BevConfig& c, const Eigen::Vector2d& center,
                                         const Eigen::Vector3d& sensor_position,
                                         const std::vector<Eigen::Vector3d>& returns);

/// Per-cell loss weights of a target grid: a target cell in a component (8-neighbours) of n cells
/// weighs clamp(full_cells / n, 1, max_weight), every other cell 1. A mover seen by a few beams (a
/// person behind a table or another person) is what the occupancy grid loses; with these weights
/// its one or two cells count about as much as a fully seen mover's five or six.
std::vector<float> small_mover_weights(const BevConfig& c, const std::vector<uint8_t>& target, int full_cells,
                                       double max_weight);

/// 1 inside the radius (cells the loss and the output use).
std::vector<uint8_t> radius_mask(const BevConfig& c);

/// Connected components (8-neighbours) of the cells with probability >= threshold: each gives
/// its probability-weighted centroid in world xy. Components in order of their first cell.
/// `component` (optional): per cell, the index of the detection it belongs to, -1 for none.
std::vector<Eigen::Vector2d> dynamic_cells_to_detections(const BevConfig& c, const Eigen::Vector2d& center,
                                                         const std::vector<float>& probability,
                                                         float threshold, int min_cells = 1,
                                                         std::vector<int>* component = nullptr);

/// Splits each detection of dynamic_cells_to_detections at its probability peaks: cells in
/// descending probability become peaks when no peak of their component lies within `radius` m;
/// every cell joins its component's nearest peak, and each peak gives the probability-weighted
/// centroid of its cells (two people side by side make one component but two peaks).
/// `component` (in: per cell, the detection index; out: the peak index).
std::vector<Eigen::Vector2d> split_at_peaks(const BevConfig& c, const Eigen::Vector2d& center,
                                            const std::vector<float>& probability, double radius,
                                            std::vector<int>& component);

}  // namespace storm::models
