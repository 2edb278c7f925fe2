#pragma once
// One job: the frames of one source fed, identical, to each chosen detector (a paired
// comparison), every frame scored against the ground truth (harness/scoring.hpp), with the
// breakdowns, curves and per-stage times that results.json carries (harness/README.md).
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "detector/detector.hpp"
#include "harness/external.hpp"
#include "harness/scoring.hpp"
#include "harness/source.hpp"

namespace storm::harness {

/// DistThresh values of the curves: 0.05, 0.10, ..., 1.00 m (k / 20).
constexpr int kCurvePoints = 20;
double curve_threshold(int k);  // k = 0 .. kCurvePoints - 1
/// The paper's table thresholds 0.75, 0.5, 0.25 m, as indices into the curve.
constexpr std::array<int, 3> kTableIdx = {14, 9, 4};
constexpr std::array<double, 3> kTableDist = {0.75, 0.5, 0.25};

/// A detector to run: a built-in name with its configuration, an external program
/// (exec:PATH[:ARGS]) or detections recorded offline (storm score).
struct DetectorSpec {
  std::string name;
  detector::DetectorConfig config;
  std::string config_source;   // "defaults", the YAML file it came from, or "exec: <command line>"
  std::optional<ExecSpec> exec;  // exec:PATH[:ARGS]
  std::shared_ptr<RecordedDetections> recorded;  // storm score --detections
  double stamp_tolerance = 1e-3;                 // s, recorded detections to a frame's stamp
  std::string config_text;                       // the --detector-config file's text (empty: defaults)
  std::string model_file, model_sha256;          // storm: the GridNet model it loads
};
/// The detector a spec names, ready for its first frame (an exec: program is started).
std::unique_ptr<detector::Detector> make_detector(const DetectorSpec& spec);
/// --exec-timeout's value checked (0 < s <= 3600); throws InputError naming it otherwise.
double exec_timeout_flag(double seconds);
struct SpecOptions {
  std::string config_file;        // YAML overrides of the built-in detectors, empty: defaults
  std::filesystem::path base;     // relative exec: paths from here (a suite file's folder), empty: cwd
  double exec_timeout = 10;       // s per frame for exec: detectors
};
/// "a,b,c" -> {"a", "b", "c"} (empty items kept, for the caller to reject).
std::vector<std::string> split_list(const std::string& list);
/// Resolves "a,b" or "all" to specs with default configs, or overrides from `config_file`
/// (empty: none); "exec:PATH[:ARGS]" items are external programs. Throws InputError naming an unknown
/// detector and the allowed names, or a missing program.
std::vector<DetectorSpec> detector_specs(const std::string& list, const SpecOptions& options = {});

/// One row of the per-frame CSV: a truth (matched or missed) or a detection the paper's matching
/// left unmatched, from the one-to-one matchings at the largest curve threshold (1 m). Matching at
/// a smaller DistThresh d keeps exactly the matches with distance <= d (the matching is greedy in
/// ascending distance), so every threshold's counts follow from these rows.
struct FrameRow {
  uint64_t frame = 0;
  double stamp = 0;
  int64_t truth_id = -1, det_id = -1;  // -1: none; det_id of a truth row: the paper's match
  double distance = 0;                 // m in the ground plane, to the marker (paper's matching)
  int64_t strict_det_id = -1;          // truth rows: the strict matching's detection (3D, box centre)
  double strict_distance = 0;          // m
  std::string kind;                    // of the truth
  uint32_t visibility = 0;             // returns on the truth
  double proximity = 0, speed = 0;     // of the truth
  int64_t belongs = -1;                // detection rows: the actor it belongs to (-1: a false positive)
  bool ignored = false;                // detection rows: it belongs to an actor outside truth (neither true nor false)
  std::string cause;                   // why a miss at 0.5 m or a false positive happened (causes.hpp)
  Eigen::Vector3d truth_pos = Eigen::Vector3d::Zero(), det_pos = Eigen::Vector3d::Zero();  // world; truth: marker
};

/// Recall of the truth in one bin of one attribute, at the three table thresholds.
struct BinCounts {
  size_t truth = 0;
  std::array<size_t, 3> found{};
};

struct DetectorResult {
  std::string name, config_source, config_text, model_file, model_sha256;
  detector::DetectorConfig config;
  std::array<Counts, kCurvePoints> curve;         // the paper's scoring, summed over the scored frames
  std::array<Counts, kCurvePoints> strict_curve;  // the strict scoring
  /// Misses at 0.5 m (paper's scoring) and false positives, by cause (frame_score.hpp): cause -> count.
  std::map<std::string, size_t> fn_causes, fp_causes;
  /// The second view of recall: the truth with at least one return in its scan ("visible"), found
  /// at the three table distances (the paper's matching), beside the whole truth ("in view").
  BinCounts visible;
  /// The longest runs of frames with one cause (a truth missed, or a detection false), longest first.
  struct Episode {
    std::string what;   // "miss" | "false_positive"
    std::string cause;
    int64_t id = -1;    // the truth's id (misses) or the detection's (false positives)
    uint64_t first = 0, last = 0;  // frames
    size_t frames = 0;
  };
  std::vector<Episode> episodes;
  /// attribute ("kind", "speed", "visibility", "proximity", "sensor_speed") -> bin label -> counts
  /// (bins in order)
  std::map<std::string, std::vector<std::pair<std::string, BinCounts>>> breakdown;
  // mean ms per scan over all frames: wall time of process() and the detector's own stages
  double ms_total = 0, ms_preprocess = 0, ms_mos = 0, ms_clustering = 0, ms_fusion = 0;
  double ms_gridnet = 0;  // storm: GridNet's thread, beside the others (not in ms_total's sum of stages)
  detector::InputWarnings warnings;
  std::vector<FrameRow> rows;  // scored frames only; without truth, every track of every frame
  std::vector<FrameDetections> detections;  // every frame's tracks, as reported
  [[nodiscard]] Metrics at(double dist, Scoring scoring = Scoring::paper) const;  // dist on the curve
  [[nodiscard]] const std::array<Counts, kCurvePoints>& counts(Scoring s) const {
    return s == Scoring::paper ? curve : strict_curve;
  }
};

struct RunResult {
  std::string command;  // the command line that ran it (harness::command_line())
  std::string version;  // storm-sil's version that ran it
  SourceInfo source;
  uint64_t frames = 0, scored_frames = 0;
  bool has_truth = true;
  double sim_ms = 0;  // mean per frame (simulation, or reading the recording)
  std::vector<DetectorResult> detectors;
};

/// What one frame gave, for per-scan lines.
struct FrameReport {
  uint64_t frame = 0;
  double stamp = 0, sim_ms = 0;
  size_t points = 0, truth_returns = 0;  // returns on the counted truth
  bool scored = false;
  std::vector<size_t> tracks;  // per detector
  std::vector<double> ms;      // per detector
};

struct RunOptions {
  double max_range = 11.0;  // m: truth beyond it is out of the detectors' reach, not counted
  double fov_min_deg = -7.0, fov_max_deg = 52.0;  // Mid-360 vertical field of view
  /// Called after each frame (done, total); for progress bars.
  std::function<void(uint64_t, uint64_t)> progress;
  std::function<void(const FrameReport&)> on_frame;
};

/// The storm command line of this process (set by run_cli), recorded in results.json.
const std::string& command_line();
void set_command_line(int argc, char** argv);

/// Whether the point `p` (world) is in view of a sensor at T_world_sensor: within range and the
/// vertical field of view.
bool counts_as_truth(const detector::Pose& T_world_sensor, const Eigen::Vector3d& p, const RunOptions& o);

/// Whether an actor counts as ground truth ("in view"): some part of its box [box_min, box_max]
/// (world, axis-aligned) is within range and the vertical field of view, occluded or not, as
/// motion capture sees it; so a person walking under a raised sensor, whose box centre is below
/// the -7 deg edge while head and shoulders are in view, is truth. Tested on the box's 5 x 5 x 5
/// lattice (corners included) and, for a sensor inside the box, true.
bool in_view(const detector::Pose& T_world_sensor, const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max,
             const RunOptions& o);

RunResult run_job(FrameSource& source, const SourceInfo& info, const std::vector<DetectorSpec>& detectors,
                  const RunOptions& options = {});

/// The bin labels of each breakdown attribute, in order (kind bins are the kinds met).
std::string speed_bin(double speed);
std::string visibility_bin(uint32_t returns);
std::string proximity_bin(double proximity);
std::string sensor_speed_bin(double speed);

}  // namespace storm::harness
