#include "sim/mid360.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::sim {

namespace {

void require(bool ok, const char* field, double value, const char* allowed) {
  if (!ok) throw std::invalid_argument(fmt::format("sensor.{} = {}: allowed {}", field, value, allowed));
}

// The pattern (see sim/README.md, "Scan pattern"). All frequencies are whole hertz, so the pattern
// repeats exactly after one second and can be tabulated; within that second no two frames repeat.
constexpr double kDesignMinDeg = -7.0;         // the pattern is designed on the stock field of view
constexpr double kDesignMaxDeg = 52.0;         // and mapped linearly onto a configured one
constexpr double kRevPerSecond = 183.0;        // azimuth spin: 1.32 deg per 4 firings
constexpr double kSweepHz = 10.0;              // elevation: top -> bottom -> top once per 100 ms
constexpr double kWobbleDeg = 2.0;             // fast elevation wobble that fills the helix's gaps
constexpr double kWobbleHz = 183.0 * 40 + 70;  // 0.38 (golden) of a cycle per revolution
constexpr double kAzWobbleDeg = 0.6;
constexpr double kAzWobbleHz = 1009.0;
// Per-line offsets: the four points of one cycle lie 2.4 deg apart in elevation (at most 3.8 with
// the wobble; MID360.md: "up to about 3") and within
// 2 deg in azimuth (on top of the 1 deg the spin adds across a cycle), as in MID360.md.
constexpr std::array<double, 4> kLineElDeg = {1.2, -0.4, 0.4, -1.2};
constexpr std::array<double, 4> kLineAzDeg = {0.0, 0.4, -0.4, 0.2};

// Inverse CDF of the target elevation density: piecewise uniform per band with the real sensor's
// shares, the last band clipped to the field of view.
double elevation_from_quantile(double q) {
  double acc = 0.0;
  for (size_t b = 0; b < kMid360BandShares.size(); ++b) {
    const double lo = kMid360BandEdgesDeg[b];
    const double hi = std::min(kMid360BandEdgesDeg[b + 1], kDesignMaxDeg);
    const double share = kMid360BandShares[b];
    if (q <= acc + share || b + 1 == kMid360BandShares.size())
      return lo + (hi - lo) * std::clamp((q - acc) / share, 0.0, 1.0);
    acc += share;
  }
  return kDesignMaxDeg;
}

// Folds a value back into [lo, hi] by reflection at the edges.
double reflect(double x, double lo, double hi) {
  if (x < lo) x = lo + (lo - x);
  if (x > hi) x = hi - (x - hi);
  return std::clamp(x, lo, hi);
}

}  // namespace

void Mid360Config::validate() const {
  require(std::isfinite(point_rate) && point_rate >= 1000 && point_rate <= 2e6, "point_rate", point_rate,
          "1000 .. 2e6 points/s");
  require(std::isfinite(frame_rate) && frame_rate >= 1 && frame_rate <= 100, "frame_rate", frame_rate,
          "1 .. 100 Hz");
  require(std::isfinite(fov_min_deg) && fov_min_deg >= -90 && fov_min_deg < 90, "fov_min_deg", fov_min_deg,
          "-90 .. 90 degrees, below fov_max_deg");
  require(std::isfinite(fov_max_deg) && fov_max_deg <= 90 && fov_max_deg > fov_min_deg, "fov_max_deg",
          fov_max_deg, "-90 .. 90 degrees, above fov_min_deg");
  require(std::isfinite(min_range) && min_range >= 0, "min_range", min_range, ">= 0 m, below max_range");
  require(std::isfinite(max_range) && max_range > min_range && max_range <= 500, "max_range", max_range,
          "above min_range and at most 500 m");
  require(std::isfinite(range_sigma) && range_sigma >= 0 && range_sigma <= 1, "range_sigma", range_sigma,
          "0 .. 1 m");
  require(std::isfinite(angle_sigma_deg) && angle_sigma_deg >= 0 && angle_sigma_deg <= 5, "angle_sigma_deg",
          angle_sigma_deg, "0 .. 5 degrees");
  require(std::isfinite(dropout) && dropout >= 0 && dropout < 1, "dropout", dropout, "0 <= dropout < 1");
  require(std::isfinite(beam_divergence_deg) && beam_divergence_deg >= 0 && beam_divergence_deg <= 2,
          "beam_divergence_deg", beam_divergence_deg, "0 .. 2 degrees");
  require(std::isfinite(mix_gap) && mix_gap > 0 && mix_gap <= 10, "mix_gap", mix_gap, "0 < mix_gap <= 10 m");
  require(points_per_frame() >= 1, "point_rate / frame_rate", point_rate / frame_rate,
          ">= 1 firing per frame");
}

uint32_t Mid360Config::points_per_frame() const {
  return static_cast<uint32_t>(std::lround(point_rate / frame_rate));
}

double Mid360Pattern::azimuth_deg(uint64_t n) const {
  const double t = static_cast<double>(n % table_.size()) / config_.point_rate;
  const double spin = 360.0 * std::fmod(kRevPerSecond * t, 1.0);
  return spin + kLineAzDeg[n % 4] + kAzWobbleDeg * std::sin(2 * M_PI * std::fmod(kAzWobbleHz * t, 1.0));
}

double Mid360Pattern::elevation_deg(uint64_t n) const {
  const double t = static_cast<double>(n % table_.size()) / config_.point_rate;
  const double phase = std::fmod(kSweepHz * t, 1.0);
  const double q = std::abs(1.0 - 2.0 * phase);  // 1 at the top, 0 at the bottom
  const double wobble = kWobbleDeg * std::sin(2 * M_PI * std::fmod(kWobbleHz * t, 1.0));
  const double design =
      reflect(elevation_from_quantile(q) + kLineElDeg[n % 4] + wobble, kDesignMinDeg, kDesignMaxDeg);
  const double scale = (config_.fov_max_deg - config_.fov_min_deg) / (kDesignMaxDeg - kDesignMinDeg);
  return config_.fov_min_deg + (design - kDesignMinDeg) * scale;
}

Mid360Pattern::Mid360Pattern(const Mid360Config& config) : config_(config) {
  config_.validate();
  const auto period = static_cast<size_t>(std::llround(config_.point_rate));  // one second
  table_.resize(period);
  for (size_t n = 0; n < period; ++n) {
    const double az = azimuth_deg(n) * kDegToRad, el = elevation_deg(n) * kDegToRad;
    const double ca = std::cos(az), sa = std::sin(az), ce = std::cos(el), se = std::sin(el);
    table_[n].dir = Eigen::Vector3f(float(ce * ca), float(ce * sa), float(se));
    table_[n].e_az = Eigen::Vector3f(float(-sa), float(ca), 0.f);
    table_[n].e_el = Eigen::Vector3f(float(-se * ca), float(-se * sa), float(ce));
  }
}

PatternStats pattern_stats(const Mid360Pattern& pattern, const Mid360Config& config, uint64_t first) {
  constexpr int kAz = 180, kEl = 30;
  const uint64_t per_frame = config.points_per_frame();
  const auto frames_per_second = static_cast<uint64_t>(std::lround(config.frame_rate));
  std::vector<uint8_t> hit(kAz * kEl, 0);
  PatternStats s;
  auto coverage = [&] {
    return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / static_cast<double>(hit.size());
  };
  for (uint64_t f = 0; f < std::max<uint64_t>(frames_per_second, 2); ++f) {
    for (uint64_t i = 0; i < per_frame; ++i) {
      const uint64_t n = (first + f) * per_frame + i;
      const Eigen::Vector3f d = pattern.beam(n).dir;
      const double el = std::asin(std::clamp(double(d.z()), -1.0, 1.0)) * kRadToDeg;
      double az = std::atan2(double(d.y()), double(d.x())) * kRadToDeg;
      if (az < 0) az += 360.0;
      const int ia = std::min(kAz - 1, static_cast<int>(az / 2.0));
      const int ie = static_cast<int>(std::floor((el - kMid360BandEdgesDeg.front()) / 2.0));
      if (ie >= 0 && ie < kEl) hit[ie * kAz + ia] = 1;
      if (f == 0) {
        for (size_t b = 0; b < s.band_share.size(); ++b)
          if (el >= kMid360BandEdgesDeg[b] && el < kMid360BandEdgesDeg[b + 1]) s.band_share[b] += 1.0;
      }
    }
    if (f == 0) s.coverage_frame = coverage();
    if (f == 1) s.coverage_two_frames = coverage();
  }
  s.coverage_second = coverage();
  for (auto& b : s.band_share) b /= static_cast<double>(per_frame);
  return s;
}

}  // namespace storm::sim
