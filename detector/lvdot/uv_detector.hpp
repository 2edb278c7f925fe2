#pragma once
// LV-DOT's UV detector (uvDetector.cpp) on the path dynamicDetector::uvDetect() takes: the depth
// image's U map (a depth histogram per column, half the columns), its lines of busy bins merged
// into boxes, and each box's rows found back in the depth image, as 3D boxes in the camera's
// optical frame. The tracker and the display images of the original are not on that path.
#include <vector>

#include <opencv2/core.hpp>

namespace storm::detector::lvdot {

/// One of the original's box3Ds: a centre and full widths in the camera optical frame (x right,
/// y down, z along the axis), metres.
struct UvBox {
  double x, y, z, x_width, y_width, z_width;
};

/// What uvDetect() sets on a new UVdetector: the depth intrinsics as its floats, the depth scale
/// (raw value / scale = metres) and max_dist = raycastMaxLength_ * 1000 (mm, as an int).
struct UvParams {
  float fx, fy, px, py;
  double depth_scale = 1000;
  int max_dist = 5000;
};

/// `depth_mm`: CV_16UC1 (0 = no return). The boxes in the order of the original's box3Ds.
/// Throws std::invalid_argument on another type.
std::vector<UvBox> uv_detect(const cv::Mat& depth_mm, const UvParams& p);

}  // namespace storm::detector::lvdot
