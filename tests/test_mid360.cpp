// The Mid-360 model against the figures of shared/MID360.md.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/mid360.hpp"
#include "sim_helpers.hpp"

using namespace storm;

TEST_CASE("pattern: elevation band shares match the real sensor's within 0.02", "[mid360]") {
  sim::Mid360Config c;
  const sim::Mid360Pattern p(c);
  for (uint64_t frame : {0, 3, 7}) {
    const auto s = sim::pattern_stats(p, c, frame);
    for (size_t b = 0; b < s.band_share.size(); ++b) {
      INFO("frame " << frame << " band " << b);
      CHECK(s.band_share[b] == Approx(sim::kMid360BandShares[b]).margin(0.02));
    }
    // Dense near the horizon, sparser at the top.
    CHECK(s.band_share.front() > s.band_share.back() + 0.05);
  }
}

TEST_CASE("pattern: coverage of 2x2 degree cells resembles the real sensor's", "[mid360]") {
  sim::Mid360Config c;
  const sim::Mid360Pattern p(c);
  const auto s = sim::pattern_stats(p, c);
  // Real sensor: 92.7 % in one frame, 96.2 % in two; no large holes after one second.
  CHECK(s.coverage_frame > 0.88);
  CHECK(s.coverage_frame < 0.97);
  CHECK(s.coverage_two_frames > 0.95);
  CHECK(s.coverage_two_frames > s.coverage_frame + 0.03);  // frames do not repeat
  CHECK(s.coverage_second > 0.995);
}

TEST_CASE("pattern: four interleaved lines, azimuth advancing about 1.31 deg per cycle", "[mid360]") {
  sim::Mid360Config c;
  const sim::Mid360Pattern p(c);
  double max_el_spread = 0, max_az_spread = 0, advance = 0;
  const int cycles = 20000;
  for (int k = 0; k < cycles; ++k) {
    double el_lo = 1e9, el_hi = -1e9, az_lo = 1e9, az_hi = -1e9;
    for (int l = 0; l < 4; ++l) {
      const uint64_t n = uint64_t(k) * 4 + uint64_t(l);
      CHECK(sim::Mid360Pattern::line(n) == l);
      el_lo = std::min(el_lo, p.elevation_deg(n));
      el_hi = std::max(el_hi, p.elevation_deg(n));
      az_lo = std::min(az_lo, p.azimuth_deg(n));
      az_hi = std::max(az_hi, p.azimuth_deg(n));
    }
    if (az_hi - az_lo < 180) max_az_spread = std::max(max_az_spread, az_hi - az_lo);
    max_el_spread = std::max(max_el_spread, el_hi - el_lo);
    double d = p.azimuth_deg(uint64_t(k + 1) * 4) - p.azimuth_deg(uint64_t(k) * 4);
    if (d < -180) d += 360;
    advance += d;
  }
  CHECK(advance / cycles == Approx(1.31).margin(0.03));
  CHECK(max_el_spread < 4.0);
  CHECK(max_az_spread < 2.0);
}

TEST_CASE("pattern: repeats after exactly one second, and every direction lies in the field of view",
          "[mid360]") {
  sim::Mid360Config c;
  c.fov_min_deg = -10;
  c.fov_max_deg = 30;
  const sim::Mid360Pattern p(c);
  CHECK(p.period_firings() == 200000);
  double lo = 90, hi = -90;
  for (uint64_t n = 0; n < p.period_firings(); n += 7) {
    const double el = std::asin(double(p.beam(n).dir.z())) * sim::kRadToDeg;
    lo = std::min(lo, el);
    hi = std::max(hi, el);
    CHECK(p.beam(n).dir.norm() == Approx(1.0).epsilon(1e-5));
  }
  CHECK(lo >= -10.0 - 1e-3);
  CHECK(hi <= 30.0 + 1e-3);
  CHECK(lo < -9.0);  // the whole field of view is swept
  CHECK(hi > 29.0);
  CHECK(p.beam(5).dir == p.beam(5 + p.period_firings()).dir);
}

TEST_CASE("sensor config: invalid values name the field and what is allowed", "[mid360][errors]") {
  auto fails = [](auto mutate, const std::string& needle) {
    sim::Mid360Config c;
    mutate(c);
    CHECK_THROWS_WITH(c.validate(), Catch::Contains(needle));
  };
  fails([](auto& c) { c.point_rate = -5; }, "sensor.point_rate = -5");
  fails([](auto& c) { c.frame_rate = 0; }, "sensor.frame_rate");
  fails(
      [](auto& c) {
        c.min_range = 5;
        c.max_range = 5;
      },
      "sensor.max_range = 5: allowed above min_range");
  fails([](auto& c) { c.fov_max_deg = 95; }, "sensor.fov_max_deg = 95: allowed -90 .. 90");
  fails([](auto& c) { c.fov_min_deg = -91; }, "sensor.fov_min_deg");
  fails([](auto& c) { c.range_sigma = std::nan(""); }, "sensor.range_sigma");
  fails([](auto& c) { c.dropout = 1.0; }, "sensor.dropout");
  sim::Mid360Config ok;
  CHECK_NOTHROW(ok.validate());
  CHECK(ok.points_per_frame() == 20000);
}
