#include "detector/detector.hpp"
#include "detector/lvdot/lvdot.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <future>
#include <memory>
#include <thread>
#include <limits>
#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

#include "common/data_path.hpp"

#include "detector/clustering.hpp"
#include "detector/dynablox/dynablox.hpp"
#include "detector/motion_segmenter.hpp"
#include "detector/worker.hpp"
#include "models/bev.hpp"
#include "models/gridnet.hpp"

namespace storm::detector {

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

class StormNgDetector final : public Detector {
 public:
  explicit StormNgDetector(const DetectorConfig& c) : impl_(c) {}
  std::vector<Track> process(const Frame& f) override { return impl_.process(f); }
  [[nodiscard]] std::string name() const override { return "storm-ng"; }
  [[nodiscard]] const StageTimes& last_times() const override { return impl_.last_times(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }
  [[nodiscard]] FrameInsight insight() const override { return {impl_.dynamic_points(), {}, 0.0}; }

 private:
  StormNg impl_;
};

// The original Dynablox (Schmid et al. 2023), followed step by step: detector/dynablox/dynablox.hpp.
class DynabloxDetector final : public Detector {
 public:
  explicit DynabloxDetector(const DetectorConfig& c) : impl_(c.dynablox) {}
  std::vector<Track> process(const Frame& f) override { return impl_.process(f); }
  [[nodiscard]] std::string name() const override { return "dynablox"; }
  [[nodiscard]] const StageTimes& last_times() const override { return impl_.last_times(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }
  [[nodiscard]] FrameInsight insight() const override { return {impl_.dynamic_points(), {}, 0.0}; }

 private:
  dynablox::Dynablox impl_;
};

// The original LV-DOT (detector/lvdot/lvdot.hpp): lvdot-nc with the depth image's branch (the
// paper's LV-DOT NC: no colour image), lvdot with YOLO's person boxes too, lvdot-lidar the LiDAR
// path alone.
class LvdotDetector final : public Detector {
 public:
  LvdotDetector(std::string name, const DetectorConfig& c, lvdot::Use use) : name_(std::move(name)), impl_(c.lvdot, use) {}
  std::vector<Track> process(const Frame& f) override { return impl_.process(f); }
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] const StageTimes& last_times() const override { return impl_.last_times(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }
  [[nodiscard]] std::string activity() const override {
    const auto& a = impl_.depth_activity();
    const double n = static_cast<double>(std::max<size_t>(1, a.ticks));
    return fmt::format("{} ticks; per tick: {:.2f} LiDAR boxes, {:.2f} depth DBSCAN boxes, {:.2f} UV boxes, {:.2f} visual "
                       "boxes (both)",
                       a.ticks, static_cast<double>(a.lidar_bboxes) / n, static_cast<double>(a.dbscan_bboxes) / n,
                       static_cast<double>(a.uv_bboxes) / n, static_cast<double>(a.visual_bboxes) / n);
  }

 private:
  std::string name_;
  lvdot::Lvdot impl_;
};

std::string resolve_model(const std::string& path) {
  if (std::filesystem::exists(path) || std::filesystem::path(path).is_absolute()) return path;
  const std::string shipped = common::data_path(path);  // installed, or the source tree's
  return std::filesystem::exists(shipped) ? shipped : path;
}

// The full STORM (paper, Fig. 2 and Algorithm 1): the OGM pipeline of STORM NG, and GridNet on the
// same scan in its own thread; after clustering, GridNet's dynamic cells become 2D detections
// (connected components) that recover tracks the 3D detections missed (eq. 8).
class StormDetector final : public Detector {
 public:
  explicit StormDetector(const DetectorConfig& c)
      : cfg_(c.gridnet), impl_(c), net_(load(c.gridnet)), worker_(worker_on(c.gridnet.cpu)) {
    net_.set_floor(cfg_.floor);
    try {
      net_.set_z_min(cfg_.z_min);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("gridnet.z_min = {}: {}", cfg_.z_min, e.what()));
    }
    if (!(cfg_.threshold > 0 && cfg_.threshold < 1))
      throw std::invalid_argument(fmt::format("gridnet.threshold = {}: allowed (0, 1)", cfg_.threshold));
    models::set_torch_threads(cfg_.threads);
  }
  std::vector<Track> process(const Frame& f) override {
    if (!frame_problem(f, last_stamp_).empty()) return impl_.process(f);  // rejected and counted there
    last_stamp_ = f.stamp;
    worker_.wait();  // the last scan's work between scans (GridNet::prepare)
    const models::ScanInput in = gridnet_input(f);
    double grid_ms = 0;
    std::promise<std::vector<Eigen::Vector2d>> answer;
    auto job = answer.get_future();
    // GridNet's thread answers this scan, then, while the fusion and the next scan's wait go on,
    // re-encodes the history for the grid the next scan will most likely use. `in` and `grid_ms`
    // are used only before the answer, which this call waits for.
    // (std::function needs a copyable task: the promise goes in by shared pointer.)
    auto reply = std::make_shared<std::promise<std::vector<Eigen::Vector2d>>>(std::move(answer));
    worker_.post([this, &in, &grid_ms, reply] {
      try {
        const auto t0 = Clock::now();
        Eigen::Vector2d center;
        const auto prob = net_.infer(in, center);
        auto dets = prob.empty() ? std::vector<Eigen::Vector2d>{} : blobs(center, prob);
        grid_ms = ms(t0, Clock::now());
        cells_.clear();  // for views: the cells over the threshold
        for (size_t k = 0; k < prob.size(); ++k)
          if (prob[k] >= static_cast<float>(cfg_.threshold))
            cells_.push_back(models::cell_center(net_.config().bev, center, static_cast<int64_t>(k)));
        reply->set_value(std::move(dets));
      } catch (...) {
        reply->set_exception(std::current_exception());
        return;
      }
      net_.prepare();
    });
    auto tracks = impl_.process(f, [&job] { return job.get(); });
    if (job.valid()) job.get();  // a frame the MOS rejected still waits for GridNet's answer
    times_ = impl_.last_times();
    times_.gridnet = grid_ms;
    return tracks;
  }
  StormDetector(const StormDetector&) = delete;
  StormDetector& operator=(const StormDetector&) = delete;
  [[nodiscard]] std::string name() const override { return "storm"; }
  [[nodiscard]] FrameInsight insight() const override {
    return {impl_.dynamic_points(), cells_, net_.config().bev.resolution};
  }
  [[nodiscard]] const StageTimes& last_times() const override { return times_; }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }

 private:
  // GridNet's dynamic cells as 2D detections: components, split at their peaks (peak_radius).
  std::vector<Eigen::Vector2d> blobs(const Eigen::Vector2d& center, const std::vector<float>& prob) const {
    const auto& bev = net_.config().bev;
    std::vector<int> component;
    auto xy = models::dynamic_cells_to_detections(bev, center, prob, static_cast<float>(cfg_.threshold),
                                                  cfg_.min_cells, cfg_.peak_radius > 0 ? &component : nullptr);
    if (cfg_.peak_radius > 0) xy = models::split_at_peaks(bev, center, prob, cfg_.peak_radius, component);
    return xy;
  }
  static int worker_on(int cpu) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (cpu < -1 || cpu >= cores)
      throw std::invalid_argument(fmt::format("gridnet.cpu = {}: allowed -1 (any core) or 0 .. {}", cpu, cores - 1));
    return cpu;
  }
  static models::GridNet load(const GridNetUse& g) {
    try {
      return models::GridNet::load(resolve_model(g.model));
    } catch (const models::ModelError& e) {
      throw std::invalid_argument(fmt::format("detector 'storm' needs GridNet: {}", e.what()));
    }
  }
  GridNetUse cfg_;
  StormNg impl_;
  models::GridNet net_;
  StageTimes times_;
  std::vector<Eigen::Vector2d> cells_;
  double last_stamp_ = -std::numeric_limits<double>::infinity();
  Worker worker_;  // GridNet's thread: this scan's answer, then its work between scans (last: ends first)
};

// STORM with a perfect GridNet: STORM NG whose Algorithm 1 second loop gets the ground-truth xy
// of every visible mover (Frame::truth_2d) as its 2D detections, under storm's fusion rules. An
// upper bound of what any network can add through the fusion, not a detector.
class StormOracleDetector final : public Detector {
 public:
  explicit StormOracleDetector(const DetectorConfig& c) : impl_(c) {}
  std::vector<Track> process(const Frame& f) override {
    if (!f.truth_2d) throw std::invalid_argument("detector 'storm-oracle' needs ground truth (Frame::truth_2d)");
    return impl_.process(f, [&f] { return *f.truth_2d; });
  }
  [[nodiscard]] std::string name() const override { return "storm-oracle"; }
  [[nodiscard]] FrameInsight insight() const override { return {impl_.dynamic_points(), {}, 0.2}; }
  [[nodiscard]] const StageTimes& last_times() const override { return impl_.last_times(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }

 private:
  StormNg impl_;
};

}  // namespace

std::string model_path(const std::string& path) { return resolve_model(path); }

models::ScanInput gridnet_input(const Frame& f) {
  models::ScanInput in;
  in.points.reserve(f.points.size());
  for (const auto& p : f.points) in.points.push_back({p.x, p.y, p.z, p.intensity});
  in.T_world_sensor = f.T_world_sensor;
  in.v_body = f.v_body;
  return in;
}

const std::vector<std::string>& available_detectors() {
  static const std::vector<std::string> names = {"storm", "storm-ng", "dynablox", "lvdot-nc", "lvdot"};
  return names;
}

bool uses_camera(const std::string& name) { return name == "lvdot" || name == "lvdot-nc"; }
bool uses_truth(const std::string& name) { return name == "storm-oracle"; }

const std::vector<std::string>& diagnostic_detectors() {
  static const std::vector<std::string> names = {"storm-oracle", "lvdot-lidar"};
  return names;
}

DetectorConfig default_config(const std::string& name) {
  DetectorConfig c;
  // STORM NG's open parameters fitted to the paper's STORM NG rows (issue 34, detector/README.md,
  // "STORM NG's open parameters"): of them only the cluster floor moves the quadcopter's rows.
  // The sensitive pipeline of before (3 points) is detector/configs/storm-ng-sensitive.yaml.
  if (name == "storm-ng" || name == "storm" || name == "storm-oracle") c.cluster.min_points = 20;
  if (name == "storm-ng") return c;
  if (name == "dynablox") return c;  // its own section, `dynablox` (the original's defaults)
  if (name == "lvdot-nc" || name == "lvdot" || name == "lvdot-lidar") return c;  // one section, `lvdot`
  if (name == "storm" || name == "storm-oracle") {  // STORM NG's defaults plus storm's fusion rules
    // Chosen on the validation seeds (scenarios/suites/validation.yaml; models/README.md): without
    // explained_2d a 2D cell beside a person's new 3D track revives the old one, and the
    // duplicates cost 0.04-0.09 of strict precision; explaining only within 0.45 m (not the 0.75
    // m gate) and splitting blobs at peaks 0.5 m apart lets a person beside another's cluster be
    // recovered. Any confirmed track may be recovered, however slow (min_speed_2d 0, as Algorithm
    // 1 writes it): people slow down in narrow places (issue 34), and a 0.3 m/s floor kept the
    // very tracks GridNet is for out (issue 35, val: +0.019 / +0.026 / +0.053 recall at 0.25 m
    // among 16 / 21 / 31 obstacles against +0.009 / +0.010 / +0.014, strict precision -0.008).
    c.tracker.explained_2d = true;
    c.tracker.explain_radius = 0.45;
    c.tracker.min_speed_2d = 0.0;
    if (name == "storm") c.gridnet.peak_radius = 0.5;
    return c;
  }
  throw std::invalid_argument(
      fmt::format("detector '{}': allowed storm, storm-ng, dynablox, lvdot-nc, lvdot (and the diagnostics "
                  "storm-oracle, fed with ground truth, and lvdot-lidar, LV-DOT's LiDAR path alone)",
                  name));
}

std::unique_ptr<Detector> make_detector(const std::string& name) {
  return make_detector(name, default_config(name));
}

std::unique_ptr<Detector> make_detector(const std::string& name, const DetectorConfig& config) {
  default_config(name);  // rejects unknown names
  if (name == "storm-ng") return std::make_unique<StormNgDetector>(config);
  if (name == "storm") return std::make_unique<StormDetector>(config);
  if (name == "storm-oracle") return std::make_unique<StormOracleDetector>(config);
  if (name == "dynablox") return std::make_unique<DynabloxDetector>(config);
  if (name == "lvdot-lidar") return std::make_unique<LvdotDetector>(name, config, lvdot::Use{false, false});
  if (name == "lvdot-nc") return std::make_unique<LvdotDetector>(name, config, lvdot::Use{true, false});
  return std::make_unique<LvdotDetector>(name, config, lvdot::Use{true, true});
}

}  // namespace storm::detector
