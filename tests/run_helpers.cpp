#include "run_helpers.hpp"

#include <catch2/catch.hpp>

namespace storm::test {

using namespace harness;

RunResult run_scenario(const std::string& file, double seconds, const std::string& detectors,
                       const std::string& config) {
  SourceInfo info;
  auto src = simulated_source(file, std::nullopt, seconds, info);
  return run_job(*src, info, detector_specs(detectors, SpecOptions{config, {}, 10}));
}

void check_same_counts(const RunResult& a, const RunResult& b, bool obstacles_known_in_both) {
  REQUIRE(a.detectors.size() == b.detectors.size());
  CHECK(a.scored_frames == b.scored_frames);
  for (size_t d = 0; d < a.detectors.size(); ++d) {
    for (const Scoring sc : {Scoring::paper, Scoring::strict})
      for (int k = 0; k < kCurvePoints; ++k) {
        const auto& x = a.detectors[d].counts(sc)[static_cast<size_t>(k)];
        const auto& y = b.detectors[d].counts(sc)[static_cast<size_t>(k)];
        INFO(a.detectors[d].name << " at " << curve_threshold(k) << " m, " << scoring_name(sc));
        CHECK(x.tp == y.tp);
        CHECK(x.fp == y.fp);
        CHECK(x.fn == y.fn);
        CHECK(x.hits == y.hits);
        CHECK(x.err_sum == Approx(y.err_sum).margin(1e-4 * static_cast<double>(x.tp + 1)));
      }
    CHECK(a.detectors[d].fn_causes == b.detectors[d].fn_causes);
    if (obstacles_known_in_both) {
      CHECK(a.detectors[d].fp_causes == b.detectors[d].fp_causes);
    } else {  // a false positive near an obstacle is "static" only where the source knows them
      auto x = a.detectors[d].fp_causes, y = b.detectors[d].fp_causes;
      for (auto* m : {&x, &y}) {
        (*m)["other"] += (*m)["static"];
        m->erase("static");
      }
      CHECK(x == y);
    }
  }
}

}  // namespace storm::test
