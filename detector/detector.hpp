#pragma once
// The detector variants behind one interface (ARCHITECTURE.md): `storm-ng` (the OGM pipeline with
// tracking), `dynablox` (the original Dynablox's pipeline on its own TSDF map: detector/dynablox/),
// `lvdot-nc` and `lvdot` (the original LV-DOT's pipeline, without and with YOLO's person boxes:
// detector/lvdot/), `storm` (STORM NG plus GridNet's 2D cells in Algorithm 1's second loop,
// GridNet in its own thread beside the OGM pipeline).
#include <memory>
#include <string>
#include <vector>

#include "detector/dynablox/config.hpp"
#include "detector/frame.hpp"
#include "detector/lvdot/config.hpp"
#include "detector/storm_ng.hpp"
#include "models/bev.hpp"

namespace storm::detector {

/// What a detector decided in its last frame beyond its tracks, for views (storm view): the points
/// it called dynamic (world frame) and GridNet's dynamic cells. Empty when it has none to show.
struct FrameInsight {
  std::vector<Vec3> dynamic_points;
  std::vector<Eigen::Vector2d> dynamic_cells;  // cell centres, world xy
  double cell_size = 0;                        // m
};

class Detector {
 public:
  virtual ~Detector() = default;
  /// Objects at the frame's stamp, world frame.
  virtual std::vector<Track> process(const Frame& frame) = 0;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual const StageTimes& last_times() const = 0;
  /// Bad input met so far (frames skipped, points dropped), never a crash.
  [[nodiscard]] virtual const InputWarnings& warnings() const = 0;
  /// For views; costs a copy, so the harness asks only when it draws.
  [[nodiscard]] virtual FrameInsight insight() const { return {}; }
  /// What its stages found over the run, one line for benches and logs (empty: nothing to say).
  [[nodiscard]] virtual std::string activity() const { return {}; }
};

/// Every variant is configured by the same structs (MOS, clustering, tracking); each name has its
/// own defaults, which a YAML file may override (harness/detector_config.hpp).
/// The full STORM's GridNet: where its weights are and how its grid becomes 2D detections.
struct GridNetUse {
  std::string model = "models/gridnet.pt";  // relative: from the working folder, else the source tree
  double threshold = 0.5;                   // dynamic probability of a cell (chosen on the val split)
  int min_cells = 2;                        // cells of a component to make a 2D detection
  double peak_radius = 0;                   // m: split components at peaks this far apart (0: never; storm: 0.5)
  int threads = 1;                          // LibTorch threads of the GridNet thread
  int cpu = -1;                             // the core GridNet's thread runs on (-1: any; pinned, the OGM
                                            // pipeline's thread keeps the other cores to itself)
  double floor = 0;                         // m: the world z of the floor (the recording's; models/bev.hpp)
  double z_min = 0.1;                       // m above the floor: the lowest point GridNet takes, whatever the
                                            // model's band (0.1: the floor's returns left out; models/README.md)
};

struct DetectorConfig : StormNgConfig {
  lvdot::Config lvdot;       // lvdot-nc, lvdot, lvdot-lidar: the original's own keys
  dynablox::Config dynablox; // dynablox only: the original's TSDF map and rules
  GridNetUse gridnet;  // storm only
};
/// The defaults of a variant. Throws std::invalid_argument naming the allowed names.
DetectorConfig default_config(const std::string& name);

/// Throws std::invalid_argument naming the allowed names, or on a bad configuration.
std::unique_ptr<Detector> make_detector(const std::string& name);
std::unique_ptr<Detector> make_detector(const std::string& name, const DetectorConfig& config);
/// A frame as GridNet takes it (points, pose, body velocity).
models::ScanInput gridnet_input(const Frame& frame);

/// Where a GridNetUse::model path is read from: as given when it exists (or is absolute), else from
/// the source tree.
std::string model_path(const std::string& path);

/// The names make_detector knows now.
const std::vector<std::string>& available_detectors();
/// Whether a built-in detector reads the frames' camera (lvdot, lvdot-nc): the harness renders it only then.
bool uses_camera(const std::string& name);
/// Whether a variant reads ground truth (Frame::truth_2d): storm-oracle only.
bool uses_truth(const std::string& name);
/// Variants outside `all` and the tables' methods: storm-oracle (storm with a perfect GridNet) and
/// lvdot-lidar (LV-DOT's LiDAR path alone: what the original's exec: reference ran).
const std::vector<std::string>& diagnostic_detectors();

}  // namespace storm::detector
