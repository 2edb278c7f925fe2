#include "detector/detector.hpp"

#include <chrono>
#include <filesystem>
#include <future>
#include <limits>
#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

#include "detector/clustering.hpp"
#include "detector/motion_segmenter.hpp"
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

// The baselines' common part: the free-space MOS, their clustering settings and timing.
class MosBaseline : public Detector {
 public:
  explicit MosBaseline(const DetectorConfig& c) : mos_(c.mos), cluster_(c.cluster) { cluster_.validate(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return mos_.warnings(); }
  [[nodiscard]] const StageTimes& last_times() const override { return times_; }

 protected:
  /// The frame through the MOS, timed into times_.mos; nullptr when the frame was rejected.
  const MosResult* segment(const Frame& f) {
    const auto t0 = Clock::now();
    const MosResult& r = mos_.process(f);
    times_ = {0.0, ms(t0, Clock::now()), 0.0, 0.0};
    return mos_.last_rejected() ? nullptr : &r;
  }
  MotionSegmenter mos_;
  ClusterConfig cluster_;
  StageTimes times_;
};

// Dynablox's rules (Schmid et al. 2023), re-implemented on our grid: a voxel becomes ever-free
// after 5 frames (0.5 s) unoccupied with no occupied neighbour, and loses the status with its
// neighbours after 150 occupied frames (15 s); clusters are seeded by the points in ever-free
// voxels and grown one voxel into the occupied voxels around them; clusters need >= 20 points and
// at most 2.5 m of extent; tracking is greedy nearest neighbour within 1 m, without a filter.
class DynabloxDetector final : public MosBaseline {
 public:
  explicit DynabloxDetector(const DetectorConfig& c) : MosBaseline(c), gate_(c.tracker.gate) {}
  std::vector<Track> process(const Frame& f) override {
    const MosResult* r = segment(f);
    if (!r) return {};
    const auto t1 = Clock::now();
    split_points(*r, *mos_.grid(), true, dynamic_, statics_);  // seeds grown one voxel
    std::vector<Detection> dets;
    for (const auto& d : cluster_detections(dynamic_, statics_, cluster_))
      if ((d.max - d.min).maxCoeff() <= kMaxExtent) dets.push_back(d);
    const auto t2 = Clock::now();
    auto out = track(f.stamp, dets);
    times_.clustering = ms(t1, t2);
    times_.fusion = ms(t2, Clock::now());
    return out;
  }
  [[nodiscard]] std::string name() const override { return "dynablox"; }
  [[nodiscard]] FrameInsight insight() const override { return {dynamic_, {}, 0.0}; }

 private:
  static constexpr double kMaxExtent = 2.5;  // m
  // Greedy nearest-neighbour association within the gate; positions are the detections'.
  std::vector<Track> track(double stamp, const std::vector<Detection>& dets) {
    std::vector<Track> out;
    std::vector<bool> taken(last_.size(), false);
    for (const auto& d : dets) {
      size_t best = last_.size();
      double best_d = gate_;
      for (size_t k = 0; k < last_.size(); ++k) {
        const double dist = (last_[k].position - d.centroid).norm();
        if (!taken[k] && dist < best_d) best_d = dist, best = k;
      }
      Track t{0, d.centroid, Eigen::Vector3d::Zero(), d.min, d.max, Source::detection_3d};
      if (best < last_.size()) {
        taken[best] = true;
        t.id = last_[best].id;
        if (stamp > last_stamp_) t.velocity = (d.centroid - last_[best].position) / (stamp - last_stamp_);
      } else {
        t.id = next_id_++;
      }
      out.push_back(t);
    }
    last_ = out;
    last_stamp_ = stamp;
    return out;
  }
  double gate_;
  std::vector<Eigen::Vector3d> dynamic_, statics_;
  std::vector<Track> last_;
  double last_stamp_ = 0;
  uint32_t next_id_ = 1;
};

// LV-DOT without its camera (detector/lvdot_nc.hpp): DBSCAN first, then motion against the
// cluster five frames earlier, a planar Kalman filter and a person-size gate.
class LvdotNcDetector final : public Detector {
 public:
  explicit LvdotNcDetector(const DetectorConfig& c) : impl_(c.lvdot) {}
  std::vector<Track> process(const Frame& f) override { return impl_.process(f); }
  [[nodiscard]] std::string name() const override { return "lvdot-nc"; }
  [[nodiscard]] const StageTimes& last_times() const override { return impl_.last_times(); }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }

 private:
  LvdotNc impl_;
};

std::string resolve_model(const std::string& path) {
  if (std::filesystem::exists(path) || std::filesystem::path(path).is_absolute()) return path;
  const auto in_source = std::filesystem::path(STORM_SOURCE_DIR) / path;
  return std::filesystem::exists(in_source) ? in_source.string() : path;
}

// The full STORM (paper, Fig. 2 and Algorithm 1): the OGM pipeline of STORM NG, and GridNet on the
// same scan in its own thread; after clustering, GridNet's dynamic cells become 2D detections
// (connected components) that recover tracks the 3D detections missed (eq. 8).
class StormDetector final : public Detector {
 public:
  explicit StormDetector(const DetectorConfig& c) : cfg_(c.gridnet), impl_(c), net_(load(c.gridnet)) {
    if (!(cfg_.threshold > 0 && cfg_.threshold < 1))
      throw std::invalid_argument(fmt::format("gridnet.threshold = {}: allowed (0, 1)", cfg_.threshold));
    models::set_torch_threads(cfg_.threads);
  }
  std::vector<Track> process(const Frame& f) override {
    if (!frame_problem(f, last_stamp_).empty()) return impl_.process(f);  // rejected and counted there
    last_stamp_ = f.stamp;
    const models::ScanInput in = gridnet_input(f);
    double grid_ms = 0;
    auto job = std::async(std::launch::async, [this, &in, &grid_ms] {
      const auto t0 = Clock::now();
      Eigen::Vector2d center;
      const auto prob = net_.infer(in, center);
      auto dets = prob.empty() ? std::vector<Eigen::Vector2d>{}
                               : models::dynamic_cells_to_detections(net_.config().bev, center, prob,
                                                                     static_cast<float>(cfg_.threshold),
                                                                     cfg_.min_cells);
      grid_ms = ms(t0, Clock::now());
      cells_.clear();  // for views: the cells over the threshold
      for (size_t k = 0; k < prob.size(); ++k)
        if (prob[k] >= static_cast<float>(cfg_.threshold))
          cells_.push_back(models::cell_center(net_.config().bev, center, static_cast<int64_t>(k)));
      return dets;
    });
    auto tracks = impl_.process(f, [&job] { return job.get(); });
    if (job.valid()) job.get();  // a frame the MOS rejected still finishes GridNet's step
    times_ = impl_.last_times();
    times_.gridnet = grid_ms;
    return tracks;
  }
  [[nodiscard]] std::string name() const override { return "storm"; }
  [[nodiscard]] FrameInsight insight() const override {
    return {impl_.dynamic_points(), cells_, net_.config().bev.resolution};
  }
  [[nodiscard]] const StageTimes& last_times() const override { return times_; }
  [[nodiscard]] const InputWarnings& warnings() const override { return impl_.warnings(); }

 private:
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
  static const std::vector<std::string> names = {"storm", "storm-ng", "dynablox", "lvdot-nc"};
  return names;
}

DetectorConfig default_config(const std::string& name) {
  DetectorConfig c;
  if (name == "storm-ng") return c;
  if (name == "dynablox") {  // 5 frames to become ever-free, 150 to lose it, >= 20 points, 1 m gate
    c.mos.tau_u = 0.5;
    c.mos.tau_o = 15.0;
    c.mos.static_spreads = true;
    c.cluster.min_points = 20;
    c.cluster.min_density = 0;
    c.tracker.gate = 1.0;
    return c;
  }
  if (name == "lvdot-nc") return c;  // its own section, `lvdot`
  if (name == "storm") return c;     // STORM NG's defaults plus gridnet
  throw std::invalid_argument(
      fmt::format("detector '{}': allowed storm, storm-ng, dynablox, lvdot-nc", name));
}

std::unique_ptr<Detector> make_detector(const std::string& name) {
  return make_detector(name, default_config(name));
}

std::unique_ptr<Detector> make_detector(const std::string& name, const DetectorConfig& config) {
  default_config(name);  // rejects unknown names
  if (name == "storm-ng") return std::make_unique<StormNgDetector>(config);
  if (name == "storm") return std::make_unique<StormDetector>(config);
  if (name == "dynablox") return std::make_unique<DynabloxDetector>(config);
  return std::make_unique<LvdotNcDetector>(config);
}

}  // namespace storm::detector
