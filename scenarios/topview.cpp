#include "scenarios/topview.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "common/atomic_file.hpp"

namespace storm::scenarios {

namespace {
cv::Scalar kind_colour(const std::string& kind) {
  if (kind == "table") return {60, 120, 200};  // BGR: brown-orange
  if (kind == "pillar") return {90, 170, 90};  // green foam
  if (kind == "panel") return {180, 140, 70};  // blue-grey
  return {130, 130, 130};
}
cv::Scalar actor_colour(size_t i) {
  static const cv::Scalar c[] = {{40, 40, 220}, {200, 60, 160}, {20, 160, 230},
                                 {160, 90, 20}, {90, 20, 140},  {30, 120, 60}};
  return c[i % 6];
}
}  // namespace

void write_top_view(const BuiltScenario& s, const std::string& png_path, int ppm) {
  const double rx = s.spec.room.size[0], ry = s.spec.room.size[1];
  const int margin = 40, legend = 180;
  const int w = static_cast<int>(rx * ppm) + 2 * margin + legend, h = static_cast<int>(ry * ppm) + 2 * margin;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(margin + (x + rx / 2) * ppm)),
                     static_cast<int>(std::lround(margin + (ry / 2 - y) * ppm)));
  };
  for (int gx = static_cast<int>(std::ceil(-rx / 2)); gx <= rx / 2; ++gx)
    cv::line(img, px(gx, -ry / 2), px(gx, ry / 2), cv::Scalar(235, 235, 235), 1);
  for (int gy = static_cast<int>(std::ceil(-ry / 2)); gy <= ry / 2; ++gy)
    cv::line(img, px(-rx / 2, gy), px(rx / 2, gy), cv::Scalar(235, 235, 235), 1);
  cv::rectangle(img, px(-rx / 2, ry / 2), px(rx / 2, -ry / 2), cv::Scalar(0, 0, 0), 2);
  for (const auto& o : s.obstacles) {
    std::vector<cv::Point> poly;
    for (const auto& c : o.footprint.corners()) poly.push_back(px(c.x(), c.y()));
    cv::fillConvexPoly(img, poly, kind_colour(o.kind), cv::LINE_AA);
    cv::polylines(img, poly, true, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  }
  // Sensor, its keep-clear circle, and its path if it moves.
  const sim::Pose T0 = s.rig.pose(0.0);
  std::vector<cv::Point> sensor_path;
  for (double t = 0; t <= s.spec.duration; t += 0.1) {
    const sim::Vec3 p = s.rig.pose(t).translation();
    sensor_path.push_back(px(p.x(), p.y()));
  }
  cv::polylines(img, sensor_path, false, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::circle(img, px(T0.translation().x(), T0.translation().y()),
             static_cast<int>(s.spec.obstacles.random.keep_clear * ppm), cv::Scalar(160, 160, 160), 1,
             cv::LINE_AA);
  cv::drawMarker(img, px(T0.translation().x(), T0.translation().y()), cv::Scalar(0, 0, 0),
                 cv::MARKER_TRIANGLE_UP, 16, 2);
  // Actors' paths: the centre of each body's box every 0.1 s while it is present.
  for (uint32_t id = 1; id <= s.world.bodies().size(); ++id) {
    const sim::Body& body = s.world.body(id);
    std::vector<cv::Point> pts;
    for (double t = std::max(0.0, body.appear); t <= s.spec.duration; t += 0.1) {
      const sim::Vec3 c = s.world.body_bounds(id, t).center();
      pts.push_back(px(c.x(), c.y()));
    }
    if (pts.empty()) continue;
    cv::polylines(img, pts, false, actor_colour(id - 1), 2, cv::LINE_AA);
    cv::circle(img, pts.front(), 5, actor_colour(id - 1), cv::FILLED, cv::LINE_AA);
  }
  // Legend.
  int y = margin + 10;
  const int lx = static_cast<int>(rx * ppm) + 2 * margin;
  auto text = [&](const std::string& t, const cv::Scalar& c) {
    cv::putText(img, t, cv::Point(lx, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
    y += 20;
  };
  text(s.spec.name, cv::Scalar(0, 0, 0));
  text(fmt::format("{:.0f} x {:.0f} m, {:.0f} s, seed {}", rx, ry, s.spec.duration, s.spec.seed),
       cv::Scalar(0, 0, 0));
  text(fmt::format("{} obstacles", s.obstacles.size()), cv::Scalar(0, 0, 0));
  for (const char* k : {"table", "pillar", "panel", "box"}) text(std::string("  ") + k, kind_colour(k));
  text("^ sensor, keep-clear", cv::Scalar(0, 0, 0));
  for (uint32_t id = 1; id <= s.world.bodies().size(); ++id)
    text(fmt::format("{} (o start)", s.world.body(id).name), actor_colour(id - 1));
  text("grid: 1 m", cv::Scalar(120, 120, 120));
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png))
    throw std::runtime_error(fmt::format("cannot encode '{}' as PNG", png_path));
  common::write_file_atomic(png_path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace storm::scenarios
