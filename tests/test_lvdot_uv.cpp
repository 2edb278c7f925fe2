// LV-DOT's UV detector (detector/lvdot/uv_detector.*): fronto-parallel patches whose U map is known
// in closed form, and the 3D boxes extract_3Dbox's formulas give for it.
//
// The U map of a W x H pixel patch at depth d (mm): the depth image's columns halved (each U column
// averages two image columns; even edges keep the patch's value), H counts in bin (d - 10) / 42 of
// each of the patch's W / 2 columns (bin width ceil(4990 / 120) = 42 for max_dist 5000 and 480
// rows). GaussianBlur(5 x 9, sigma 10) nearly averages 5 columns and 9 bins: with H = 220 every bin
// within +-4 of the patch's holds 23..26 in its inner columns, 3/5 of that (>= 14) in its edge
// columns and 2/5 (<= 10) in the columns next to it, so against u_min = 3 * 4 = 12 the busy bins
// are exactly bins b-4..b+4 of the patch's own columns. Each row's line (x, width one short, as
// upstream) merges with the rows under it into one U box of height 8 (also one short).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "detector/lvdot/uv_detector.hpp"

using namespace storm::detector::lvdot;

namespace {

constexpr UvParams kParams{400.0F, 400.0F, 320.0F, 240.0F};  // depth_scale 1000, max_dist 5000

cv::Mat patch(int col0, int row0, int width, int height, uint16_t mm) {
  cv::Mat d = cv::Mat::zeros(480, 640, CV_16UC1);
  d(cv::Rect(col0, row0, width, height)).setTo(mm);
  return d;
}

// extract_3Dbox's formulas, in its number types, for a U box (column x, width, bins bin0..bin1) and
// the image rows y_up..y_down it found.
UvBox expected(int x, int width, int bin0, int bin1, int y_up, int y_down) {
  const float bin_width = std::ceil(static_cast<float>(kParams.max_dist - 10) / 120.0F);  // 42
  const float near = static_cast<float>(bin0) * bin_width + 10.0F;
  const auto far = static_cast<float>(static_cast<double>(static_cast<float>(bin1 - bin0) * bin_width) * 1.3 +
                                      static_cast<double>(near));
  const int y_w = static_cast<int>((near + far) / 2.0F);
  const auto im_x = static_cast<size_t>((x + width / 2) * 2);
  const auto im_x_width = static_cast<size_t>(width * 2);
  const auto im_y = static_cast<size_t>((y_down + y_up) / 2);
  const auto im_y_width = static_cast<size_t>(y_down - y_up);  // wraps when no row was found
  const auto yw = static_cast<float>(y_w);
  return {
      static_cast<double>((static_cast<float>(im_x) - kParams.px) * yw / kParams.fx) / 1000.0,
      static_cast<double>((static_cast<float>(im_y) - kParams.py) * yw / kParams.fy) / 1000.0,
      static_cast<double>(y_w) / 1000.0,
      static_cast<double>(static_cast<float>(im_x_width * static_cast<size_t>(y_w)) / kParams.fx) / 1000.0,
      static_cast<double>(static_cast<float>(im_y_width * static_cast<size_t>(y_w)) / kParams.fy) / 1000.0,
      static_cast<double>(far - near) / 1000.0};
}

void require_same(const UvBox& a, const UvBox& b) {
  REQUIRE(a.x == b.x);
  REQUIRE(a.y == b.y);
  REQUIRE(a.z == b.z);
  REQUIRE(a.x_width == b.x_width);
  REQUIRE(a.y_width == b.y_width);
  REQUIRE(a.z_width == b.z_width);
}

}  // namespace

TEST_CASE("lvdot uv: no depth, no box, an empty image gives none and another type throws", "[lvdot]") {
  CHECK(uv_detect(cv::Mat::zeros(480, 640, CV_16UC1), kParams).empty());
  CHECK(uv_detect(cv::Mat(), kParams).empty());
  CHECK_THROWS_AS(uv_detect(cv::Mat::zeros(480, 640, CV_32FC1), kParams), std::invalid_argument);
}

TEST_CASE("lvdot uv: a wall patch at 2 m is one box from its U map bins and its rows", "[lvdot]") {
  // Image columns 200..299, rows 100..319 at 2000 mm: U columns 100..149 (line x 100, width 49),
  // bin (2000 - 10) / 42 = 47, busy bins 43..51. Depths near 43 * 42 + 10 = 1816, far 1816 + 1.3 *
  // 8 * 42 = 2252.8 hold the wall, and a row counts when it and the 15 below it do: rows 100..304.
  const std::vector<UvBox> boxes = uv_detect(patch(200, 100, 100, 220, 2000), kParams);
  REQUIRE(boxes.size() == 1);
  require_same(boxes[0], expected(100, 49, 43, 51, 100, 304));
  // In numbers: centre depth int((1816 + 2252.8) / 2) = 2034 mm, the 49 U columns (98 image
  // columns) at 2.034 m, and x at image column 248.
  CHECK(boxes[0].z == 2.034);
  CHECK(boxes[0].x_width == Approx(98 * 2034.0 / 400 / 1000).epsilon(1e-6));
  CHECK(boxes[0].x == Approx((248 - 320) * 2034.0 / 400 / 1000).epsilon(1e-6));
  CHECK(boxes[0].y_width == Approx(204 * 2034.0 / 400 / 1000).epsilon(1e-6));
  CHECK(boxes[0].z_width == Approx(0.4368).epsilon(1e-6));
}

TEST_CASE("lvdot uv: at or past max_dist a wall gives no box", "[lvdot]") {
  CHECK(uv_detect(patch(200, 100, 100, 220, 5000), kParams).empty());
  CHECK(uv_detect(patch(200, 100, 100, 220, 6000), kParams).empty());
}

TEST_CASE("lvdot uv: a U box under 25 bins of area is dropped", "[lvdot]") {
  // At 40 mm the patch is in bin 0; the blur's 9 bins, mirrored at the map's top, leave bins 0..4
  // busy (height 4). 14 image columns are 7 U columns, the shortest line kept (length > 6), width
  // 6: area 24. Two more image columns: width 7, area 28, kept.
  CHECK(uv_detect(patch(200, 100, 14, 220, 40), kParams).empty());
  const std::vector<UvBox> kept = uv_detect(patch(200, 100, 16, 220, 40), kParams);
  REQUIRE(kept.size() == 1);
  require_same(kept[0], expected(100, 7, 0, 4, 100, 304));
}

TEST_CASE("lvdot uv: a box none of whose rows has 15 in depth below keeps the original's wrapped height",
          "[lvdot]") {
  // The wall with every 8th row a hole: the U map hardly changes (192 counts a column), but no run
  // of 16 rows is whole, so y_up stays 480 and y_down 0: y at row 240, and y_down - y_up as size_t.
  cv::Mat d = patch(200, 100, 100, 220, 2000);
  for (int r = 100; r < 320; r += 8) d.row(r).setTo(0);
  const std::vector<UvBox> boxes = uv_detect(d, kParams);
  REQUIRE(boxes.size() == 1);
  require_same(boxes[0], expected(100, 49, 43, 51, 480, 0));
  CHECK(boxes[0].y == 0.0);
  CHECK(boxes[0].y_width > 1e13);
}
