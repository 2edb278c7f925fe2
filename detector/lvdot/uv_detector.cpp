// UVdetector as dynamicDetector::uvDetect() drives it (uvDetector.cpp): the constructor's
// defaults, then detect() = extract_U_map() + extract_bb() (+ extract_bird_view(), whose boxes
// only the tracker and the display read, left out) and extract_3Dbox(). Kept from the original:
// its number types (the uint8_t histSize and bin index of the U map, the float histSize and bin
// width of extract_3Dbox, float box maths, size_t image coordinates), its integer divisions, loop
// bounds and line-merging by toppest parent, the area >= 25 check and the 1.3 depth factor.
//
// Where the original's behaviour is undefined we do the closest safe thing:
//  - extract_3Dbox's `j + check + 1` reads up to 14 rows past the image's bottom (heap memory
//    after the resized image) for rows near it; here a row outside the image fails the check.
//  - rows / 4 == 0 as a uint8_t (rows < 4, or a multiple of 1024 rows): the original divides by
//    zero, takes int(ceil(inf)) and writes into a U map of no rows; here: no boxes.
//  - a bin index at or past the U map's rows (only for a float-rounded bin width on a huge
//    max_dist) is written past the U map; here the pixel is skipped.
//  - int(value / depthScale_ * 1000) out of int's range (a tiny depth scale): INT_MIN, the
//    original's x86 result (x86_int), which fails the range test; depth_scale <= 0 or NaN gives no
//    pixel in range, hence no boxes.
// Defined but odd, kept: a box none of whose rows passes the check keeps y_up = rows, y_down = 0,
// so its y centre is row rows / 2 and y_down - y_up wraps as size_t: y_width is ~1.8e19 / fy.
#include "detector/lvdot/uv_detector.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "detector/lvdot/types.hpp"

namespace storm::detector::lvdot {

namespace {

// UVdetector's constructor; none of these is a parameter of LV-DOT.
constexpr int kRowDownsample = 4;
constexpr float kColScale = 0.5F;
constexpr int kMinDist = 10;  // mm
constexpr float kThresholdPoint = 3;
constexpr float kThresholdLine = 2;
constexpr int kMinLengthLine = 6;
constexpr int kNumCheck = 15;  // extract_3Dbox's rows below a row that must lie in the box's depths


// (float(raw) / depthScale_) * 1000.0, in double as the original evaluates it, for every 16-bit
// value at once (the same numbers, looked up instead of divided per pixel).
class MmTable {
 public:
  explicit MmTable(double scale) : mm_(65536) {
    for (size_t raw = 0; raw < mm_.size(); ++raw)
      mm_[raw] = static_cast<double>(static_cast<float>(raw)) / scale * 1000.0;
  }
  [[nodiscard]] double operator()(uint16_t raw) const { return mm_[raw]; }

 private:
  std::vector<double> mm_;
};

// extract_U_map: per column, how many pixels fall in each depth bin (saturating at 255), blurred.
// (The original walks column by column; a saturating count comes out the same in any order.)
cv::Mat u_map(const cv::Mat& rescaled, uint8_t hist, const UvParams& p, const MmTable& mm) {
  const int bin_width =
      static_cast<int>(std::ceil(static_cast<float>(p.max_dist - kMinDist) / static_cast<float>(hist)));
  cv::Mat u = cv::Mat::zeros(hist, rescaled.cols, CV_8UC1);
  for (int row = 0; row < rescaled.rows; ++row)
    for (int col = 0; col < rescaled.cols; ++col) {
      const int v = x86_int(mm(rescaled.at<uint16_t>(row, col)));
      if (v > kMinDist && v < p.max_dist) {
        const auto bin = static_cast<uint8_t>((v - kMinDist) / bin_width);  // wraps as the original's uint8_t
        if (bin >= u.rows) continue;
        uchar& c = u.at<uchar>(bin, col);
        if (c < 255) ++c;
      }
    }
  cv::GaussianBlur(u, u, cv::Size(5, 9), 10, 10);
  return u;
}

// The original's UVbox: a line of a U map row (a Rect of height 0) and the toppest line it joins.
struct Line {
  int id;
  int toppest_parent_id;
  cv::Rect bb;
};

// merge_two_UVbox: the union of two boxes, as a Rect from its corners (br() is exclusive, and so
// the union's width and height stay one short, as with every line's).
cv::Rect merge(const cv::Rect& f, const cv::Rect& s) {
  const int top = std::min(f.y, s.y), left = std::min(f.x, s.x);
  const int bottom = std::max(f.br().y, s.br().y), right = std::max(f.br().x, s.br().x);
  return {left, top, right - left, bottom - top};
}

// extract_bb: runs of busy bins along each row become lines; a line takes the toppest parent of
// the lines above it that share its columns; lines with one toppest parent make one box.
std::vector<cv::Rect> u_boxes(const cv::Mat& u) {
  const int u_min = static_cast<int>(kThresholdPoint * static_cast<float>(kRowDownsample));
  std::vector<int> mask(static_cast<size_t>(u.rows) * static_cast<size_t>(u.cols), 0);
  const auto m = [&](int r, int c) -> int& {
    return mask[static_cast<size_t>(r) * static_cast<size_t>(u.cols) + c];
  };
  std::vector<Line> lines;
  int sum_line = 0, max_line = 0, length_line = 0, seg_id = 0;
  for (int row = 0; row < u.rows; ++row)
    for (int col = 0; col < u.cols; ++col) {
      const int v = u.at<uchar>(row, col);
      if (v >= u_min) {
        ++length_line;
        sum_line += v;
        max_line = std::max(v, max_line);
      }
      if (v >= u_min && col != u.cols - 1) continue;
      // A line ends before `col`; at the row's end `col` steps past it either way, so a line cut by
      // a quiet last bin reaches one bin too far, as in the original.
      if (col == u.cols - 1) ++col;
      if (length_line > kMinLengthLine &&
          static_cast<float>(sum_line) > kThresholdLine * static_cast<float>(max_line)) {
        ++seg_id;
        const int left = col - length_line, right = col - 1;
        lines.push_back({seg_id, seg_id, cv::Rect(left, row, right - left, 0)});
        for (int c = left; c < right; ++c) m(row, c) = seg_id;  // the line's last bin left out, as upstream
        if (row != 0)
          for (int c = left; c < right; ++c) {
            const int parent = m(row - 1, c);
            if (parent == 0) continue;
            const int top = lines[static_cast<size_t>(parent - 1)].toppest_parent_id;
            if (top < lines.back().toppest_parent_id) {
              lines.back().toppest_parent_id = top;
            } else {
              for (Line& l : lines)
                if (l.toppest_parent_id == top) l.toppest_parent_id = lines.back().toppest_parent_id;
            }
          }
      }
      sum_line = max_line = length_line = 0;
    }
  std::vector<cv::Rect> boxes;
  for (size_t b = 0; b < lines.size(); ++b) {
    if (lines[b].id != lines[b].toppest_parent_id) continue;
    for (size_t s = b + 1; s < lines.size(); ++s)
      if (lines[s].toppest_parent_id == lines[b].id) lines[b].bb = merge(lines[b].bb, lines[s].bb);
    if (lines[b].bb.area() >= 25) boxes.push_back(lines[b].bb);
  }
  return boxes;
}

// extract_3Dbox for one U map box: the rows of its columns (all but the last) that start 16 rows
// in a row within its depths [near, far], and the box from them and the bins. The original checks
// the 15 rows under each row one by one; a row passes exactly when the run of in-depth rows that
// starts at it is 16 long, which one pass from the bottom counts.
UvBox box_3d(const cv::Mat& rescaled, const cv::Rect& bb, float bin_width, const UvParams& p, const MmTable& table) {
  const int x = bb.x, width = bb.width;
  int y_up = rescaled.rows, y_down = 0;
  const float near = static_cast<float>(bb.y) * bin_width + static_cast<float>(kMinDist);
  const float depth_of_depth = static_cast<float>(bb.br().y - bb.y) * bin_width;
  const auto far = static_cast<float>(static_cast<double>(depth_of_depth) * 1.3 + static_cast<double>(near));
  const auto in_depth = [&](int r, int c) {
    const auto v = static_cast<float>(table(rescaled.at<uint16_t>(r, c)));
    return v >= near && v <= far;  // NaN: out, as the original's two tests give it
  };
  std::vector<int> run(static_cast<size_t>(rescaled.rows) + 1);
  for (int i = x; i < x + width; ++i) {
    run[static_cast<size_t>(rescaled.rows)] = 0;  // past the image: the original reads on (undefined)
    for (int j = rescaled.rows - 1; j >= 0; --j)
      run[static_cast<size_t>(j)] = in_depth(j, i) ? run[static_cast<size_t>(j) + 1] + 1 : 0;
    for (int j = 0; j < rescaled.rows - 1; ++j)
      if (run[static_cast<size_t>(j)] >= kNumCheck + 1) {
        y_up = std::min(y_up, j);
        y_down = std::max(y_down, j);
      }
  }
  const auto im_x = static_cast<size_t>(static_cast<float>(x + width / 2) / kColScale);
  const auto im_x_width = static_cast<size_t>(static_cast<float>(width) / kColScale);
  const int y_w = static_cast<int>((near + far) / 2.0F);
  const auto im_y = static_cast<size_t>((y_down + y_up) / 2);
  const auto im_y_width = static_cast<size_t>(y_down - y_up);  // wraps when no row passed
  // size_t - float and * int in float; size_t * int in size_t, then / float.
  UvBox b{};
  b.x = static_cast<double>((static_cast<float>(im_x) - p.px) * static_cast<float>(y_w) / p.fx);
  b.y = static_cast<double>((static_cast<float>(im_y) - p.py) * static_cast<float>(y_w) / p.fy);
  b.x_width = static_cast<double>(static_cast<float>(im_x_width * static_cast<size_t>(y_w)) / p.fx);
  b.y_width = static_cast<double>(static_cast<float>(im_y_width * static_cast<size_t>(y_w)) / p.fy);
  b.z = static_cast<double>(y_w);
  b.z_width = static_cast<double>(far - near);
  b.x /= 1000.0;
  b.y /= 1000.0;
  b.z /= 1000.0;
  b.x_width /= 1000.0;
  b.y_width /= 1000.0;
  b.z_width /= 1000.0;
  return b;
}

}  // namespace

std::vector<UvBox> uv_detect(const cv::Mat& depth_mm, const UvParams& p) {
  if (depth_mm.empty()) return {};  // uvDetect() skips an empty image
  if (depth_mm.type() != CV_16UC1) throw std::invalid_argument("uv_detect: depth image must be CV_16UC1");
  const auto hist = static_cast<uint8_t>(depth_mm.rows / kRowDownsample);
  if (hist == 0) return {};
  // Both stages resize alike; one resize serves both.
  cv::Mat rescaled;
  cv::resize(depth_mm, rescaled, cv::Size(), static_cast<double>(kColScale), 1);
  thread_local std::unique_ptr<MmTable> table;  // per thread, rebuilt when the scale changes
  thread_local double table_scale = 0;
  if (!table || table_scale != p.depth_scale) {
    table = std::make_unique<MmTable>(p.depth_scale);
    table_scale = p.depth_scale;
  }
  const MmTable& mm = *table;
  const std::vector<cv::Rect> boxes = u_boxes(u_map(rescaled, hist, p, mm));
  // extract_3Dbox's histSize is a float of rows / 4, not the U map's uint8_t.
  const auto hist_3d = static_cast<float>(depth_mm.rows / kRowDownsample);
  const float bin_width = std::ceil(static_cast<float>(p.max_dist - kMinDist) / hist_3d);
  std::vector<UvBox> out;
  out.reserve(boxes.size());
  for (const cv::Rect& bb : boxes) out.push_back(box_3d(rescaled, bb, bin_width, p, mm));
  return out;
}

}  // namespace storm::detector::lvdot
