#pragma once
// The Livox Mid-360 model: configuration, the non-repetitive scan pattern, and its statistics.
// The pattern is documented in sim/README.md ("Scan pattern"); the figures it is checked against
// are those of ../shared/MID360.md.
#include <array>
#include <cstdint>
#include <vector>

#include "sim/types.hpp"

namespace storm::sim {

struct Mid360Config {
  double point_rate = 200000.0;  // points/s; consecutive points 1/point_rate apart (5 us)
  double frame_rate = 10.0;      // Hz; a frame holds point_rate / frame_rate firings
  double fov_min_deg = -7.0;     // vertical field of view, degrees above the sensor's xy plane
  double fov_max_deg = 52.0;
  double min_range = 0.1;         // m; returns closer than this are dropped (blind zone)
  double max_range = 40.0;        // m; nothing returns from farther
  double range_sigma = 0.02;      // m, 1 sigma, along the ray
  double angle_sigma_deg = 0.15;  // 1 sigma, on each of the two axes across the ray
  double dropout = 0.0;           // probability that a return is lost
  // Mixed returns (Livox's "threadlike noise"): the beam's footprint is this wide (full angle);
  // where it straddles the edges of two objects whose ranges differ by less than mix_gap, the
  // two echoes merge into one return at a range between them. 0: a thin beam, no mixing.
  double beam_divergence_deg = 0.0;
  double mix_gap = 1.0;  // m

  /// Throws std::invalid_argument naming the field, its value and what is allowed.
  void validate() const;
  [[nodiscard]] uint32_t points_per_frame() const;
  [[nodiscard]] double point_period() const { return 1.0 / point_rate; }
  [[nodiscard]] double frame_period() const { return 1.0 / frame_rate; }
};

constexpr int kMid360Lines = 4;

/// Beam directions of the pattern, tabulated over its period of one second. Firing n (counted from
/// t = 0) is at time n / point_rate, on line n mod 4, in direction beam(n).
class Mid360Pattern {
 public:
  explicit Mid360Pattern(const Mid360Config& config);

  struct Beam {
    Eigen::Vector3f dir;   // unit direction in the sensor frame
    Eigen::Vector3f e_az;  // unit tangent along increasing azimuth
    Eigen::Vector3f e_el;  // unit tangent along increasing elevation
  };
  [[nodiscard]] const Beam& beam(uint64_t firing) const { return table_[firing % table_.size()]; }
  [[nodiscard]] static uint16_t line(uint64_t firing) { return static_cast<uint16_t>(firing % kMid360Lines); }
  /// The closed form behind the table, in degrees, for firing n.
  [[nodiscard]] double azimuth_deg(uint64_t firing) const;
  [[nodiscard]] double elevation_deg(uint64_t firing) const;
  [[nodiscard]] size_t period_firings() const { return table_.size(); }

 private:
  Mid360Config config_;
  std::vector<Beam> table_;
};

/// Elevation bands of ../shared/MID360.md and the share of a frame's points the real sensor puts in
/// each (from its published scan table).
constexpr std::array<double, 7> kMid360BandEdgesDeg = {-7, 3, 13, 23, 33, 43, 53};
constexpr std::array<double, 6> kMid360BandShares = {0.21, 0.17, 0.18, 0.16, 0.15, 0.13};

struct PatternStats {
  std::array<double, 6> band_share{};  // of the first frame's firings, per kMid360BandEdgesDeg band
  double coverage_frame = 0;           // share of 2 x 2 degree cells (180 x 30) hit by one frame
  double coverage_two_frames = 0;      // ... by two consecutive frames
  double coverage_second = 0;          // ... by one second of frames
};
/// Statistics of the beam directions (no scene: every firing counts), starting at frame `first`.
PatternStats pattern_stats(const Mid360Pattern& pattern, const Mid360Config& config, uint64_t first = 0);

}  // namespace storm::sim
