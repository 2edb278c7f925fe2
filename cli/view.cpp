// storm view: bird's-eye views like the paper's Figure 1, one panel per detector side by side, as
// PNG snapshots and an MJPEG AVI video. The detectors run here and each frame is scored with the
// paper's matching at 0.5 m; reports/bev_view.hpp draws what they gave.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "common/atomic_file.hpp"
#include "harness/run.hpp"
#include "harness/scoring.hpp"
#include "harness/source.hpp"
#include "reports/bev_view.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"

namespace storm::cli {

using namespace harness;
namespace fs = std::filesystem;

namespace {

constexpr double kViewMatch = 0.5;  // m: DistThresh of the MISS / FP marks

struct Panel {
  std::string name;
  std::unique_ptr<detector::Detector> det;
  reports::BevTrails trails;
};

/// What `tracks` gave on frame `sf`, scored against `truth` (those in view) at kViewMatch: the
/// points the detector calls dynamic (its MOS points, or, for detectors that do not expose them,
/// the points inside its tracks' boxes), missed truth, tracks that belong to no moving object.
reports::BevFrame view_frame(const SourceFrame& sf, const std::vector<Eigen::Vector3d>& world, const detector::FrameInsight& ins,
                             const std::vector<TruthObject>& truth, const std::vector<detector::Track>& tracks,
                             uint64_t frame, bool camera) {
  reports::BevFrame f;
  if (camera && sf.frame.camera) {  // the image's left and right edges, 5 m out (LV-DOT's depth range)
    const auto& c = *sf.frame.camera;
    const Eigen::Vector3d o = c.T_world_camera.translation();
    f.frustum.push_back(o.head<2>());
    for (const double u : {0.0, static_cast<double>(c.width)}) {
      Eigen::Vector3d d = c.T_world_camera.linear() * Eigen::Vector3d((u - c.cx) / c.fx, 0.0, 1.0);
      d.z() = 0;
      f.frustum.push_back((o + 5.0 * d.normalized() * std::hypot((u - c.cx) / c.fx, 1.0)).head<2>());
    }
  }
  f.frame = frame;
  f.stamp = sf.frame.stamp;
  f.sensor = sf.frame.T_world_sensor.translation();
  f.points = &world;
  f.dynamic_cells = ins.dynamic_cells;
  f.cell_size = ins.cell_size;
  if (!ins.dynamic_points.empty()) {
    f.dynamic_points = ins.dynamic_points;
  } else {
    for (const auto& q : world)
      for (const auto& t : tracks) {
        const Eigen::Vector3d lo = t.box_min.cwiseMin(t.position - Eigen::Vector3d::Constant(0.2));
        const Eigen::Vector3d hi = t.box_max.cwiseMax(t.position + Eigen::Vector3d::Constant(0.2));
        if ((q.array() >= lo.array() - 0.1).all() && (q.array() <= hi.array() + 0.1).all()) {
          f.dynamic_points.push_back(q);
          break;
        }
      }
  }
  std::vector<Eigen::Vector3d> tp, dp;
  for (const auto& t : truth) tp.push_back(t.reference);
  for (const auto& t : tracks) dp.push_back(t.position);
  const auto matches = match_pairs(tp, dp, kViewMatch, true);
  std::vector<bool> truth_hit(truth.size(), false), det_hit(tracks.size(), false);
  for (const auto& m : matches) truth_hit[m.truth] = det_hit[m.detection] = true;
  std::vector<ActorExtent> extents;
  for (const auto& a : sf.truth) extents.push_back({a.reference, a.box_min, a.box_max});
  for (size_t i = 0; i < tracks.size(); ++i) {
    const auto& t = tracks[i];
    const bool hit = det_hit[i] || belongs_to(t.position, extents) >= 0;
    f.tracks.push_back({t.id, t.position, t.box_min, t.box_max, !hit});
  }
  for (size_t i = 0; i < truth.size(); ++i) f.truth.push_back({truth[i].reference, !truth_hit[i]});
  f.true_positives = matches.size();
  return f;
}

std::pair<uint64_t, uint64_t> parse_frames(const std::string& s, uint64_t total) {
  const size_t dash = s.find('-');
  const auto num = [&](const std::string& v) -> uint64_t {
    if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError(fmt::format("--frames {}: expected A-B, frame indices from 0 (e.g. 0-99)", s));
    return std::stoull(v);
  };
  if (dash == std::string::npos) throw UsageError(fmt::format("--frames {}: expected A-B (e.g. 0-99)", s));
  const uint64_t a = num(s.substr(0, dash)), b = num(s.substr(dash + 1));
  if (a > b || b >= total)
    throw UsageError(fmt::format("--frames {}: allowed 0 <= A <= B <= {} (the run has {} frames)", s, total - 1, total));
  return {a, b};
}

// The room as the views draw it: its floor and the obstacles' footprints.
reports::BevRoom room_of(const scenarios::BuiltScenario& built) {
  reports::BevRoom room;
  room.size_x = built.spec.room.size[0];
  room.size_y = built.spec.room.size[1];
  for (const auto& o : built.obstacles) {
    room.obstacles.emplace_back();
    for (const auto& c : o.footprint.corners()) room.obstacles.back().push_back(c);
  }
  return room;
}

}  // namespace

// storm view's options and help.
static VerbOptions view_verb_options() {
  VerbOptions opts(
      "storm view",
      "Bird's-eye views of a scenario like the paper's Figure 1, one panel per detector side by\n"
      "side: obstacles (grey), the scan's points (grey; orange: called dynamic by the detector),\n"
      "ground truth as red rings (thick + MISS: no detection within 0.5 m), tracks as coloured\n"
      "boxes with ids and trails (FP: no truth within 0.5 m), GridNet's dynamic cells shaded\n"
      "(storm), time, frame and counts. Writes DIR/view.avi (MJPEG, 10 fps) and PNG snapshots\n"
      "DIR/view_<frame>.png every --png-every frames. The detectors run from frame 0, so the\n"
      "views of --frames A-B show the state they reached.\n\n"
      "examples:\n  storm view scenarios/paper/humans_16.yaml --detector storm,storm-ng --frames 100-199 --out "
      "out/view\n  storm view scenarios/paper/quad_26.yaml --detector storm-ng,dynablox,lvdot-nc --out out/q26\n");
  opts.add()("detector", "detectors, comma separated (exec:PATH[:ARGS] too)",
                     cxxopts::value<std::string>()->default_value("storm-ng"))(
      "detector-config", "YAML overrides of the detectors' configurations", cxxopts::value<std::string>())(
      "frames", "frames A-B to draw (0-based, inclusive; default all)", cxxopts::value<std::string>())(
      "seconds", "simulated time, s (default: the scenario's duration)", cxxopts::value<double>())(
      "seed", "replace the scenario's seed", cxxopts::value<uint64_t>())(
      "png-every", "a PNG snapshot every N drawn frames (default 10; 0: none)", cxxopts::value<int>())(
      "scale", "pixels per metre (default: fits the room in 560 px, at most 60)", cxxopts::value<double>())(
      "out", "output folder", cxxopts::value<std::string>())(
      "scenario", "scenario file", cxxopts::value<std::vector<std::string>>());
  opts.positional("scenario", "SCENARIO");
  return opts;
}

int cmd_view(int argc, char** argv) {
  VerbOptions opts = view_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const std::string file = one_positional(r, "scenario", "name one scenario file");
  if (!r.count("out")) throw UsageError("--out DIR is required");
  const fs::path out = r["out"].as<std::string>();
  const int png_every = r.count("png-every") ? r["png-every"].as<int>() : 10;
  if (png_every < 0 || png_every > 100000) throw UsageError(fmt::format("--png-every {}: allowed 0 .. 100000", png_every));
  const std::optional<uint64_t> seed = seed_flag(r);
  const auto specs = detector_specs(r["detector"].as<std::string>(), spec_options(r));
  const auto built = scenarios::build_scenario(scenarios::load_scenario(file), seed);  // the room and obstacles
  SourceInfo info;
  auto src = simulated_source(file, seed, seconds_or_scenario(r), info, 0, camera_used(specs));
  const auto [first, last] =
      r.count("frames") ? parse_frames(r["frames"].as<std::string>(), src->frames()) : std::pair<uint64_t, uint64_t>{0, src->frames() - 1};
  const reports::BevRoom room = room_of(built);
  const double rz = built.spec.room.size[2];
  double ppm = std::min(60.0, 560.0 / std::max(room.size_x, room.size_y));
  if (r.count("scale")) {
    ppm = r["scale"].as<double>();
    if (!(ppm >= 5 && ppm <= 200)) throw UsageError(fmt::format("--scale {}: allowed 5 .. 200 px per m", ppm));
  }
  const reports::BevView view(room, ppm, 0.15, rz - 0.15);
  std::vector<Panel> panels;
  for (const auto& s : specs) panels.push_back({s.name, make_detector(s), {}});
  const cv::Size size = view.size(panels.size());
  common::ensure_writable_dir(out);
  const fs::path video = out / "view.avi", tmp = out / ".view.avi.tmp.avi";
  cv::VideoWriter writer(tmp.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                         built.sim_config.sensor.frame_rate, size);
  if (!writer.isOpened()) throw common::OutputError(fmt::format("{}: cannot open a video for writing", tmp.string()));
  writer.set(cv::VIDEOWRITER_PROP_QUALITY, 80);
  const std::string legend = fmt::format(
      "{} (seed {})   grey: static points / obstacles   orange: dynamic points   red ring: truth "
      "(thick + MISS: missed at {} m)   boxes: tracks (FP: false)   violet: GridNet cells",
      info.name, info.seed.value_or(0), kViewMatch) + (camera_used(specs) ? "   cyan: the camera's view" : "");
  RunOptions ro;
  uint64_t written = 0;
  size_t pngs = 0;
  std::vector<Eigen::Vector3d> world;
  const bool with_truth_2d = truth_used(specs);
  for (uint64_t k = 0; k <= last; ++k) {
    SourceFrame sf = src->get(k);
    if (with_truth_2d) sf.frame.truth_2d = truth_2d(sf.truth);  // storm-oracle's
    std::vector<TruthObject> truth;
    for (const auto& t : sf.truth)
      if (in_view(sf.sensor_truth.value_or(sf.frame.T_world_sensor), t.box_min, t.box_max, ro)) truth.push_back(t);
    if (k >= first) detector::deskew(sf.frame, world);
    std::vector<cv::Mat> row;
    for (auto& p : panels) {
      const auto tracks = p.det->process(sf.frame);
      if (k >= first)
        row.push_back(view.panel(p.name, view_frame(sf, world, p.det->insight(), truth, tracks, k,
                                                       detector::uses_camera(p.name)), p.trails));
      else
        p.trails.clear();
    }
    if (k < first) continue;
    const cv::Mat img = view.compose(row, legend);
    writer.write(img);
    if (png_every > 0 && ((k - first) % static_cast<uint64_t>(png_every) == 0 || k == last)) {
      std::vector<uchar> png;
      cv::imencode(".png", img, png);
      common::write_file_atomic(out / fmt::format("view_{:06d}.png", k),
                                std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      ++pngs;
    }
    ++written;
  }
  writer.release();
  fs::rename(tmp, video);
  fmt::print("{}: {} frames ({}-{}) x {} panels, {} x {} px: {} ({:.0f} fps), {} PNG snapshots in {}\n", info.name,
             written, first, last, panels.size(), size.width, size.height, video.string(),
             built.sim_config.sensor.frame_rate, pngs, out.string());
  return 0;
}

}  // namespace storm::cli
