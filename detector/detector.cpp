#include "detector/detector.hpp"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "detector/clustering.hpp"
#include "detector/motion_segmenter.hpp"

namespace storm::detector {

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::vector<Track> as_tracks(const std::vector<Detection>& dets) {
  std::vector<Track> out;
  for (const auto& d : dets)
    out.push_back({0, d.centroid, Eigen::Vector3d::Zero(), d.min, d.max, Source::detection_3d});
  return out;
}

class StormNgDetector final : public Detector {
 public:
  std::vector<Track> process(const Frame& f) override { return impl_.process(f); }
  [[nodiscard]] std::string name() const override { return "storm-ng"; }
  [[nodiscard]] const StageTimes& last_times() const override { return impl_.last_times(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }

 private:
  StormNg impl_;
};

// Dynablox's rules: free-space MOS, clusters kept by a minimum point count (its noise filter),
// each cluster reported as a detection (no tracking).
class DynabloxDetector final : public Detector {
 public:
  DynabloxDetector() {
    cluster_.min_points = 20;
    cluster_.min_density = 0;
  }
  std::vector<Track> process(const Frame& f) override {
    const auto t0 = Clock::now();
    const MosResult& r = mos_.process(f);
    const auto t1 = Clock::now();
    if (mos_.last_rejected()) return {};
    dynamic_.clear();
    statics_.clear();
    for (size_t i = 0; i < r.world.size(); ++i)
      if (r.used[i]) (r.dynamic[i] ? dynamic_ : statics_).push_back(r.world[i]);
    auto out = as_tracks(cluster_detections(dynamic_, statics_, cluster_));
    times_ = {0.0, ms(t0, t1), ms(t1, Clock::now()), 0.0};
    return out;
  }
  [[nodiscard]] std::string name() const override { return "dynablox"; }
  [[nodiscard]] const InputWarnings& warnings() const override { return mos_.warnings(); }
  [[nodiscard]] const StageTimes& last_times() const override { return times_; }

 private:
  MotionSegmenter mos_;
  ClusterConfig cluster_;
  std::vector<Eigen::Vector3d> dynamic_, statics_;
  StageTimes times_;
};

// LV-DOT without its camera: cluster every point above the floor, then classify whole clusters
// as dynamic when most of their points are (by the same free-space MOS). An object touching an
// obstacle merges with it and the merged cluster is mostly static: the failure mode the paper
// describes for cluster-first methods.
class LvdotNcDetector final : public Detector {
 public:
  LvdotNcDetector() {
    cluster_.min_points = 10;
    cluster_.min_density = 0;
    cluster_.nn_check = false;
    cluster_.voxel = 0.25;
  }
  std::vector<Track> process(const Frame& f) override {
    const auto t0 = Clock::now();
    const MosResult& r = mos_.process(f);
    const auto t1 = Clock::now();
    if (mos_.last_rejected()) return {};
    std::vector<Eigen::Vector3d> above;
    std::vector<uint8_t> moving;
    for (size_t i = 0; i < r.world.size(); ++i)
      if (r.used[i] && r.world[i].z() > kFloor) {
        above.push_back(r.world[i]);
        moving.push_back(r.dynamic[i]);
      }
    std::vector<Track> out;
    for (const auto& c : cluster_indices(above, cluster_.voxel)) {
      if (static_cast<int>(c.size()) < cluster_.min_points) continue;
      size_t dyn = 0;
      for (const size_t i : c) dyn += moving[i];
      if (static_cast<double>(dyn) < 0.5 * static_cast<double>(c.size())) continue;
      Track t;
      t.box_min = Eigen::Vector3d::Constant(1e300);
      t.box_max = -t.box_min;
      for (const size_t i : c) {
        t.position += above[i] / static_cast<double>(c.size());
        t.box_min = t.box_min.cwiseMin(above[i]);
        t.box_max = t.box_max.cwiseMax(above[i]);
      }
      out.push_back(t);
    }
    times_ = {0.0, ms(t0, t1), ms(t1, Clock::now()), 0.0};
    return out;
  }
  [[nodiscard]] std::string name() const override { return "lvdot-nc"; }
  [[nodiscard]] const InputWarnings& warnings() const override { return mos_.warnings(); }
  [[nodiscard]] const StageTimes& last_times() const override { return times_; }

 private:
  static constexpr double kFloor = 0.15;  // m above the world's z = 0 (the floor)
  MotionSegmenter mos_;
  ClusterConfig cluster_;
  StageTimes times_;
};

}  // namespace

const std::vector<std::string>& available_detectors() {
  static const std::vector<std::string> names = {"storm-ng", "dynablox", "lvdot-nc"};
  return names;
}

std::unique_ptr<Detector> make_detector(const std::string& name) {
  if (name == "storm-ng") return std::make_unique<StormNgDetector>();
  if (name == "dynablox") return std::make_unique<DynabloxDetector>();
  if (name == "lvdot-nc") return std::make_unique<LvdotNcDetector>();
  if (name == "storm")
    throw std::invalid_argument(
        "detector 'storm' needs GridNet (models/), which is not built yet; allowed now: "
        "storm-ng, dynablox, lvdot-nc");
  throw std::invalid_argument(fmt::format("detector '{}': allowed storm-ng, dynablox, lvdot-nc", name));
}

}  // namespace storm::detector
