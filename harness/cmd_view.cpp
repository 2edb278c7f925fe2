// storm view: bird's-eye views like the paper's Figure 1, one panel per detector side by side, as
// PNG snapshots and an MJPEG AVI video: obstacles, the scan's points coloured by the detector's
// decision, ground truth as red rings (missed: thick, marked MISS), tracks as coloured boxes with
// ids and trails (false positives marked FP), GridNet's dynamic cells shaded.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <deque>
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "harness/cli.hpp"
#include "harness/run.hpp"
#include "harness/scoring.hpp"
#include "harness/source.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/io.hpp"

namespace storm::harness {

namespace fs = std::filesystem;

namespace {

constexpr double kViewMatch = 0.5;  // m: DistThresh of the MISS / FP marks
constexpr size_t kTrail = 15;       // frames of a track's trail

cv::Scalar track_colour(uint32_t id) {
  static const cv::Scalar c[] = {{200, 120, 0},  {0, 150, 0},    {180, 0, 180}, {0, 140, 220},
                                 {120, 80, 200}, {150, 150, 0},  {0, 90, 160},  {200, 60, 90}};
  return c[id % 8];
}

struct Panel {
  std::string name;
  std::unique_ptr<detector::Detector> det;
  std::map<uint32_t, std::deque<Eigen::Vector2d>> trails;
};

class Canvas {
 public:
  Canvas(double rx, double ry, double ppm) : rx_(rx), ry_(ry), ppm_(ppm) {
    w_ = static_cast<int>(std::lround(rx * ppm)) + 2 * kMargin;
    h_ = static_cast<int>(std::lround(ry * ppm)) + 2 * kMargin + kHeader;
  }
  [[nodiscard]] cv::Point px(double x, double y) const {
    return {static_cast<int>(std::lround(kMargin + (x + rx_ / 2) * ppm_)),
            static_cast<int>(std::lround(kHeader + kMargin + (ry_ / 2 - y) * ppm_))};
  }
  [[nodiscard]] int w() const { return w_; }
  [[nodiscard]] int h() const { return h_; }
  [[nodiscard]] double ppm() const { return ppm_; }
  static constexpr int kMargin = 20, kHeader = 46;

 private:
  double rx_, ry_, ppm_;
  int w_ = 0, h_ = 0;
};

void text(cv::Mat& img, const std::string& t, cv::Point at, double scale, const cv::Scalar& c, int thick = 1) {
  cv::putText(img, t, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, thick, cv::LINE_AA);
}

/// One detector's panel of one frame.
cv::Mat draw_panel(const Canvas& cv_, const cv::Mat& background, Panel& p, const SourceFrame& sf,
                   const std::vector<TruthObject>& truth, const std::vector<detector::Track>& tracks,
                   uint64_t frame, double z_lo, double z_hi) {
  cv::Mat img = background.clone();
  const detector::FrameInsight ins = p.det->insight();
  // GridNet's dynamic cells, shaded.
  if (!ins.dynamic_cells.empty()) {
    cv::Mat shade = img.clone();
    const double h = ins.cell_size / 2;
    for (const auto& c : ins.dynamic_cells)
      cv::rectangle(shade, cv_.px(c.x() - h, c.y() + h), cv_.px(c.x() + h, c.y() - h), cv::Scalar(230, 170, 240),
                    cv::FILLED);
    cv::addWeighted(shade, 0.6, img, 0.4, 0, img);
  }
  // Points: static grey, dynamic by the detector's decision (its MOS points, or, for detectors
  // that do not expose them, the points inside its tracks' boxes).
  std::vector<detector::Vec3> world;
  detector::deskew(sf.frame, world);
  const auto inside_track = [&](const detector::Vec3& q) {
    for (const auto& t : tracks) {
      const Eigen::Vector3d lo = t.box_min.cwiseMin(t.position - Eigen::Vector3d::Constant(0.2));
      const Eigen::Vector3d hi = t.box_max.cwiseMax(t.position + Eigen::Vector3d::Constant(0.2));
      if ((q.array() >= lo.array() - 0.1).all() && (q.array() <= hi.array() + 0.1).all()) return true;
    }
    return false;
  };
  for (const auto& q : world) {
    if (q.z() < z_lo || q.z() > z_hi) continue;  // floor and ceiling returns would hide the obstacles
    const cv::Point a = cv_.px(q.x(), q.y());
    if (a.x >= 0 && a.y >= 0 && a.x < img.cols && a.y < img.rows) img.at<cv::Vec3b>(a) = cv::Vec3b(150, 150, 150);
  }
  const auto draw_dynamic = [&](const detector::Vec3& q) {
    cv::circle(img, cv_.px(q.x(), q.y()), 1, cv::Scalar(0, 120, 255), cv::FILLED);
  };
  if (!ins.dynamic_points.empty()) {
    for (const auto& q : ins.dynamic_points) draw_dynamic(q);
  } else {
    for (const auto& q : world)
      if (inside_track(q)) draw_dynamic(q);
  }
  // The paper's scoring at kViewMatch: which truth (its marker) is missed, which track belongs to
  // no moving object (a false positive).
  std::vector<Eigen::Vector3d> tp, dp;
  for (const auto& t : truth) tp.push_back(t.reference);
  for (const auto& t : tracks) dp.push_back(t.position);
  const auto matches = match_pairs(tp, dp, kViewMatch, true);
  std::vector<bool> truth_hit(truth.size(), false), det_hit(tracks.size(), false);
  for (const auto& m : matches) truth_hit[m.truth] = det_hit[m.detection] = true;
  std::vector<ActorExtent> extents;
  for (const auto& a : sf.truth) extents.push_back({a.reference, a.box_min, a.box_max});
  for (size_t i = 0; i < tracks.size(); ++i) det_hit[i] = det_hit[i] || belongs_to(tracks[i].position, extents) >= 0;
  // Tracks: boxes, ids, trails.
  std::map<uint32_t, std::deque<Eigen::Vector2d>> trails;
  for (size_t i = 0; i < tracks.size(); ++i) {
    const auto& t = tracks[i];
    auto& trail = trails[t.id];
    if (const auto it = p.trails.find(t.id); it != p.trails.end()) trail = it->second;
    trail.push_back(t.position.head<2>());
    while (trail.size() > kTrail) trail.pop_front();
    const cv::Scalar c = track_colour(t.id);
    for (size_t k = 1; k < trail.size(); ++k)
      cv::line(img, cv_.px(trail[k - 1].x(), trail[k - 1].y()), cv_.px(trail[k].x(), trail[k].y()), c, 1,
               cv::LINE_AA);
    Eigen::Vector2d lo = t.box_min.head<2>(), hi = t.box_max.head<2>();
    if ((hi - lo).maxCoeff() < 0.1) lo = t.position.head<2>().array() - 0.2, hi = t.position.head<2>().array() + 0.2;
    cv::rectangle(img, cv_.px(lo.x(), hi.y()), cv_.px(hi.x(), lo.y()), c, 2, cv::LINE_AA);
    const cv::Point label = cv_.px(lo.x(), hi.y()) + cv::Point(0, -4);
    text(img, det_hit[i] ? std::to_string(t.id) : fmt::format("{} FP", t.id), label, 0.42,
         det_hit[i] ? c : cv::Scalar(200, 0, 200), det_hit[i] ? 1 : 2);
  }
  p.trails = std::move(trails);
  // Ground truth: red rings; missed ones thick and marked.
  const int ring = std::max(4, static_cast<int>(std::lround(0.35 * cv_.ppm())));
  for (size_t i = 0; i < truth.size(); ++i) {
    const cv::Point a = cv_.px(truth[i].reference.x(), truth[i].reference.y());
    cv::circle(img, a, ring, cv::Scalar(0, 0, 230), truth_hit[i] ? 1 : 3, cv::LINE_AA);
    if (!truth_hit[i]) text(img, "MISS", a + cv::Point(ring + 2, ring), 0.45, cv::Scalar(0, 0, 230), 2);
  }
  // Sensor.
  const auto s = sf.frame.T_world_sensor.translation();
  cv::drawMarker(img, cv_.px(s.x(), s.y()), cv::Scalar(0, 0, 0), cv::MARKER_TRIANGLE_UP, 14, 2);
  // Header: detector, time, frame, counts.
  const size_t tp_n = matches.size();
  text(img, p.name, {8, 18}, 0.55, cv::Scalar(0, 0, 0), 2);
  text(img,
       fmt::format("t {:6.2f} s  frame {}  TP {}  FP {}  MISS {}", sf.frame.stamp, frame, tp_n,
                   tracks.size() - tp_n, truth.size() - tp_n),
       {8, 38}, 0.45, cv::Scalar(40, 40, 40));
  return img;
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

}  // namespace

int cmd_view(int argc, char** argv) {
  cxxopts::Options opts(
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
  opts.add_options()("detector", "detectors, comma separated (exec:PATH[:ARGS] too)",
                     cxxopts::value<std::string>()->default_value("storm-ng"))(
      "detector-config", "YAML overrides of the detectors' configurations", cxxopts::value<std::string>())(
      "frames", "frames A-B to draw (0-based, inclusive; default all)", cxxopts::value<std::string>())(
      "seconds", "simulated time, s (default: the scenario's duration)", cxxopts::value<double>())(
      "seed", "replace the scenario's seed", cxxopts::value<uint64_t>())(
      "png-every", "a PNG snapshot every N drawn frames (default 10; 0: none)", cxxopts::value<int>())(
      "scale", "pixels per metre (default: fits the room in 560 px, at most 60)", cxxopts::value<double>())(
      "out", "output folder", cxxopts::value<std::string>())("h,help", "show this help")(
      "scenario", "scenario file", cxxopts::value<std::vector<std::string>>());
  opts.parse_positional({"scenario"});
  opts.positional_help("SCENARIO");
  const auto r = opts.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts.help());
    return 0;
  }
  if (!r.count("scenario") || r["scenario"].as<std::vector<std::string>>().size() != 1)
    throw UsageError("name one scenario file");
  if (!r.count("out")) throw UsageError("--out DIR is required");
  const std::string file = r["scenario"].as<std::vector<std::string>>().front();
  const fs::path out = r["out"].as<std::string>();
  const int png_every = r.count("png-every") ? r["png-every"].as<int>() : 10;
  if (png_every < 0 || png_every > 100000) throw UsageError(fmt::format("--png-every {}: allowed 0 .. 100000", png_every));
  std::optional<uint64_t> seed;
  if (r.count("seed")) seed = r["seed"].as<uint64_t>();
  SpecOptions so;
  if (r.count("detector-config")) so.config_file = r["detector-config"].as<std::string>();
  const auto specs = detector_specs(r["detector"].as<std::string>(), so);
  const auto built = scenarios::build_scenario(scenarios::load_scenario(file), seed);  // the room and obstacles
  SourceInfo info;
  auto src = simulated_source(file, seed, r.count("seconds") ? seconds_flag(r["seconds"].as<double>()) : 0.0, info);
  const auto [first, last] =
      r.count("frames") ? parse_frames(r["frames"].as<std::string>(), src->frames()) : std::pair<uint64_t, uint64_t>{0, src->frames() - 1};
  const double rx = built.spec.room.size[0], ry = built.spec.room.size[1], rz = built.spec.room.size[2];
  double ppm = std::min(60.0, 560.0 / std::max(rx, ry));
  if (r.count("scale")) {
    ppm = r["scale"].as<double>();
    if (!(ppm >= 5 && ppm <= 200)) throw UsageError(fmt::format("--scale {}: allowed 5 .. 200 px per m", ppm));
  }
  const Canvas canvas(rx, ry, ppm);
  // The static background: grid, walls, obstacle footprints.
  cv::Mat background(canvas.h(), canvas.w(), CV_8UC3, cv::Scalar(255, 255, 255));
  for (double gx = std::ceil(-rx / 2); gx <= rx / 2; gx += 1)
    cv::line(background, canvas.px(gx, -ry / 2), canvas.px(gx, ry / 2), cv::Scalar(238, 238, 238), 1);
  for (double gy = std::ceil(-ry / 2); gy <= ry / 2; gy += 1)
    cv::line(background, canvas.px(-rx / 2, gy), canvas.px(rx / 2, gy), cv::Scalar(238, 238, 238), 1);
  for (const auto& o : built.obstacles) {
    std::vector<cv::Point> poly;
    for (const auto& c : o.footprint.corners()) poly.push_back(canvas.px(c.x(), c.y()));
    cv::fillConvexPoly(background, poly, cv::Scalar(205, 205, 205), cv::LINE_AA);
    cv::polylines(background, poly, true, cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
  }
  cv::rectangle(background, canvas.px(-rx / 2, ry / 2), canvas.px(rx / 2, -ry / 2), cv::Scalar(0, 0, 0), 2);

  std::vector<Panel> panels;
  for (const auto& s : specs) panels.push_back({s.name, make_detector(s), {}});
  const int legend_h = 24;
  const cv::Size size(canvas.w() * static_cast<int>(panels.size()), canvas.h() + legend_h);
  sim::ensure_writable_dir(out);
  const fs::path video = out / "view.avi", tmp = out / ".view.avi.tmp.avi";
  cv::VideoWriter writer(tmp.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                         built.sim_config.sensor.frame_rate, size);
  if (!writer.isOpened()) throw sim::OutputError(fmt::format("{}: cannot open a video for writing", tmp.string()));
  writer.set(cv::VIDEOWRITER_PROP_QUALITY, 80);
  RunOptions ro;
  uint64_t written = 0;
  size_t pngs = 0;
  for (uint64_t k = 0; k <= last; ++k) {
    const SourceFrame sf = src->get(k);
    std::vector<TruthObject> truth;
    for (const auto& t : sf.truth)
      if (in_view(sf.sensor_truth.value_or(sf.frame.T_world_sensor), t.box_min, t.box_max, ro)) truth.push_back(t);
    std::vector<cv::Mat> row;
    for (auto& p : panels) {
      const auto tracks = p.det->process(sf.frame);
      if (k >= first) row.push_back(draw_panel(canvas, background, p, sf, truth, tracks, k, 0.15, rz - 0.15));
      else p.trails.clear();
    }
    if (k < first) continue;
    cv::Mat img;
    cv::hconcat(row, img);
    cv::Mat legend(legend_h, img.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    text(legend,
         fmt::format("{} (seed {})   grey: static points / obstacles   orange: dynamic points   red ring: truth "
                     "(thick + MISS: missed at {} m)   boxes: tracks (FP: false)   violet: GridNet cells",
                     info.name, info.seed.value_or(0), kViewMatch),
         {8, 16}, 0.4, cv::Scalar(60, 60, 60));
    cv::vconcat(img, legend, img);
    writer.write(img);
    if (png_every > 0 && ((k - first) % static_cast<uint64_t>(png_every) == 0 || k == last)) {
      std::vector<uchar> png;
      cv::imencode(".png", img, png);
      sim::write_file_atomic(out / fmt::format("view_{:06d}.png", k),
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

}  // namespace storm::harness
