#include "detector/storm_ng.hpp"

#include <chrono>
#include <functional>

namespace storm::detector {

StormNg::StormNg(const StormNgConfig& config) : config_(config), mos_(config.mos), tracker_(config.tracker) {
  config_.cluster.validate();
}

std::vector<Track> StormNg::process(const Frame& frame) { return process(frame, {}); }

std::vector<Track> StormNg::process(const Frame& frame,
                                    const std::function<std::vector<Eigen::Vector2d>()>& detections_2d) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const auto t0 = Clock::now();
  const MosResult& mos = mos_.process(frame);  // de-skews as it goes (pre-processing inside)
  const auto t1 = Clock::now();
  if (mos_.last_rejected()) return {};  // a bad frame: skipped, the tracks as they were
  std::vector<Eigen::Vector3d>& dynamic = dynamic_;
  std::vector<Eigen::Vector3d>& statics = statics_;
  split_points(mos, *mos_.grid(), config_.grow, dynamic, statics);
  const auto detections = cluster_detections(dynamic, statics, config_.cluster);
  const auto t2 = Clock::now();
  auto tracks = tracker_.step(frame.stamp, detections,
                              detections_2d ? detections_2d() : std::vector<Eigen::Vector2d>{});
  const auto t3 = Clock::now();
  times_ = {0.0, ms(t0, t1), ms(t1, t2), ms(t2, t3)};
  return tracks;
}

}  // namespace storm::detector
