// filterLVBBoxes step by step (steps 1-5 of the original), keeping what it does where it is
// surprising:
// - step 3 gathers, for each LiDAR box a visual box overlaps, every other visual box overlapping
//   that LiDAR box, processed or not and as often as it overlaps, and merges them all (a cloud
//   may then hold a visual cluster's points twice);
// - step 5 projects every 3D box into the colour image with integer pixels (C++'s truncation),
//   boxes behind the camera included (their projection is mirrored), and matches each YOLO box
//   to the 3D box of its best pixel IoU; a double too large for an int becomes INT_MIN and int
//   products wrap, as the compiled original's instructions give them;
// - a split point is assigned to the YOLO box whose horizontal edge distance is smallest (its
//   "signed distance" is horizontal only), and a split box is dropped when its x width is not
//   positive (the original tests x_width twice and never y).
#include "detector/lvdot/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

#include <Eigen/LU>

namespace storm::detector::lvdot {

namespace {

// int arithmetic that wraps on overflow, as the compiled original's does.
int wrap(int64_t v) { return static_cast<int>(static_cast<uint32_t>(static_cast<uint64_t>(v))); }

Box merged(double xmin, double xmax, double ymin, double ymax, double zmin, double zmax) {
  Box b;
  b.x = (xmin + xmax) / 2;
  b.y = (ymin + ymax) / 2;
  b.z = (zmin + zmax) / 2;
  b.x_width = xmax - xmin;
  b.y_width = ymax - ymin;
  b.z_width = zmax - zmin;
  return b;
}

// getBestOverlapBBox: the first box of the highest IoU above 0, -1 for none.
int best_overlap(const Box& box, const std::vector<Box>& targets, double& best) {
  best = 0;
  int at = -1;
  for (size_t i = 0; i < targets.size(); ++i) {
    const double iou = box_iou(box, targets[i]);
    if (iou > best) {
      best = iou;
      at = static_cast<int>(i);
    }
  }
  return at;
}

// calcPcFeat's centre: each coordinate divided by the count, then summed.
Eigen::Vector3d cloud_center(const Points& pts) {
  Eigen::Vector3d c(0, 0, 0);
  const int n = static_cast<int>(pts.size());
  for (const auto& p : pts) {
    c(0) += p(0) / n;
    c(1) += p(1) / n;
    c(2) += p(2) / n;
  }
  return c;
}

struct Pixel {
  int x, y;
};
Pixel project(const ColorCamera& cam, const Eigen::Vector3d& p) {
  return {x86_int((cam.fx * p(0) + cam.cx * p(2)) / p(2)), x86_int((cam.fy * p(1) + cam.cy * p(2)) / p(2))};
}

// Step 5's matching: the 3D box each YOLO box overlaps best in the image (-1: none).
std::vector<int> best_boxes(const Detections& in, const std::vector<YoloBox>& yolo, const ColorCamera& cam) {
  const Eigen::Matrix3d r_inv = cam.pose.orientation.inverse();
  struct Rect {
    int tl_x, tl_y, br_x, br_y;
  };
  std::vector<Rect> projected;
  for (const Box& b : in.boxes) {
    Eigen::Vector3d c, s;
    transform_box({b.x, b.y, b.z}, {b.x_width, b.y_width, b.z_width}, -r_inv * cam.pose.position, r_inv, c, s);
    const Pixel tl = project(cam, {c(0) - s(0) / 2, c(1) - s(1) / 2, c(2)});
    const Pixel br = project(cam, {c(0) + s(0) / 2, c(1) + s(1) / 2, c(2)});
    // The message holds tl and br - tl; reading it back adds them again.
    const int w = wrap(int64_t{br.x} - tl.x), h = wrap(int64_t{br.y} - tl.y);
    projected.push_back({tl.x, tl.y, wrap(int64_t{tl.x} + w), wrap(int64_t{tl.y} + h)});
  }
  std::vector<int> best_3d(yolo.size(), -1);
  for (size_t i = 0; i < yolo.size(); ++i) {
    const int tx = x86_int(yolo[i].x), ty = x86_int(yolo[i].y);
    const int bx = wrap(int64_t{tx} + x86_int(yolo[i].size_x)), by = wrap(int64_t{ty} + x86_int(yolo[i].size_y));
    double best = 0;
    int at = -1;
    for (size_t j = 0; j < projected.size(); ++j) {
      const Rect& r = projected[j];
      const auto x_ov = static_cast<double>(std::max(0, wrap(int64_t{std::min(r.br_x, bx)} - std::max(r.tl_x, tx))));
      const auto y_ov = static_cast<double>(std::max(0, wrap(int64_t{std::min(r.br_y, by)} - std::max(r.tl_y, ty))));
      const double inter = x_ov * y_ov;
      const auto area = static_cast<double>(
          wrap(int64_t{wrap(int64_t{r.br_x} - r.tl_x)} * int64_t{wrap(int64_t{r.br_y} - r.tl_y)}));
      const auto area_t =
          static_cast<double>(wrap(int64_t{wrap(int64_t{bx} - tx)} * int64_t{wrap(int64_t{by} - ty)}));
      const double uni = area + area_t - inter;
      const double iou = uni == 0 ? 0 : inter / uni;
      if (iou > best) {
        best = iou;
        at = static_cast<int>(j);
      }
    }
    if (best > 0.0) best_3d[i] = at;
  }
  return best_3d;
}

// Step 5's split: a 3D box with several YOLO boxes, one box per YOLO box from the points that
// project nearest inside it (horizontally).
void split_box(const Points& cloud, const std::vector<int>& ids, const std::vector<YoloBox>& yolo,
               const ColorCamera& cam, Detections& out) {
  const Eigen::Matrix3d r_inv = cam.pose.orientation.inverse();
  std::vector<int> assignment(cloud.size(), -1);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d pc = r_inv * (cloud[i] - cam.pose.position);
    const Pixel px = project(cam, pc);
    int closest = std::numeric_limits<int>::max();
    for (const int y : ids) {
      const int x_min = x86_int(yolo[static_cast<size_t>(y)].x), y_min = x86_int(yolo[static_cast<size_t>(y)].y);
      const int x_max = wrap(int64_t{x_min} + x86_int(yolo[static_cast<size_t>(y)].size_x));
      const int y_max = wrap(int64_t{y_min} + x86_int(yolo[static_cast<size_t>(y)].size_y));
      if (px.x >= x_min && px.x <= x_max && px.y >= y_min && px.y <= y_max) {
        const int d = std::max(wrap(int64_t{x_min} - px.x), wrap(int64_t{px.x} - x_max));
        if (d < closest) {
          assignment[i] = y;
          closest = d;
        }
      }
    }
  }
  std::vector<bool> taken(cloud.size(), false);
  for (const int y : ids) {
    auto sub = std::make_shared<Points>();
    for (size_t i = 0; i < cloud.size(); ++i)
      if (!taken[i] && assignment[i] == y) {
        sub->push_back(cloud[i]);
        taken[i] = true;
      }
    if (sub->empty()) continue;
    Eigen::Vector3d center(0, 0, 0);  // computeCenter: the sum, then divided
    for (const auto& p : *sub) center += p;
    center /= static_cast<double>(sub->size());
    double x0 = std::numeric_limits<double>::max(), x1 = std::numeric_limits<double>::lowest();
    double y0 = x0, y1 = x1, z0 = x0, z1 = x1;
    for (const auto& p : *sub) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
      z0 = std::min(z0, p.z());
      z1 = std::max(z1, p.z());
    }
    Box b = merged(x0, x1, y0, y1, z0, z1);
    if (b.x_width <= 0) continue;
    b.is_dynamic = b.is_human = true;
    out.boxes.push_back(b);
    out.clusters.push_back(std::move(sub));
    out.centers.push_back(center);
  }
}

// Step 5: YOLO's boxes on the 3D boxes.
Detections apply_yolo(Detections in, const std::vector<YoloBox>& yolo, const ColorCamera& cam) {
  const std::vector<int> best_3d = best_boxes(in, yolo, cam);
  std::map<int, std::vector<int>> yolo_of;
  for (size_t i = 0; i < best_3d.size(); ++i)
    if (best_3d[i] >= 0 && best_3d[i] < static_cast<int>(in.boxes.size())) yolo_of[best_3d[i]].push_back(static_cast<int>(i));
  Detections out;
  for (size_t k = 0; k < in.boxes.size(); ++k) {
    const auto it = yolo_of.find(static_cast<int>(k));
    if (it == yolo_of.end() || it->second.size() == 1) {
      if (it != yolo_of.end()) in.boxes[k].is_dynamic = in.boxes[k].is_human = true;
      out.boxes.push_back(in.boxes[k]);
      out.clusters.push_back(in.clusters[k]);
      out.centers.push_back(in.centers[k]);
      continue;
    }
    split_box(*in.clusters[k], it->second, yolo, cam, out);
  }
  return out;
}

}  // namespace

double box_iou(const Box& a, const Box& b, bool ignore_zmin) {
  double va = a.x_width * a.y_width * a.z_width, vb = b.x_width * b.y_width * b.z_width;
  const double l1y = a.y + a.y_width / 2. - (b.y - b.y_width / 2.), l2y = b.y + b.y_width / 2. - (a.y - a.y_width / 2.);
  const double l1x = a.x + a.x_width / 2. - (b.x - b.x_width / 2.), l2x = b.x + b.x_width / 2. - (a.x - a.x_width / 2.);
  double l1z = a.z + a.z_width / 2. - (b.z - b.z_width / 2.), l2z = b.z + b.z_width / 2. - (a.z - a.z_width / 2.);
  if (ignore_zmin) {
    const double zmin = std::max(a.z - a.z_width / 2., b.z - b.z_width / 2.);
    va = a.x_width * a.y_width * (a.z_width / 2. + (a.z - zmin));
    vb = b.x_width * b.y_width * (b.z_width / 2. + (b.z - zmin));
    l1z = a.z + a.z_width / 2. - zmin;
    l2z = b.z + b.z_width / 2. - zmin;
  }
  double ox = std::min(l1x, l2x), oy = std::min(l1y, l2y), oz = std::min(l1z, l2z);
  if (std::max(l1x, l2x) <= std::max(a.x_width, b.x_width)) ox = std::min(a.x_width, b.x_width);
  if (std::max(l1y, l2y) <= std::max(a.y_width, b.y_width)) oy = std::min(a.y_width, b.y_width);
  if (std::max(l1z, l2z) <= std::max(a.z_width, b.z_width)) oz = std::min(a.z_width, b.z_width);
  const double ov = ox * oy * oz;
  double iou = ov / (va + vb - ov);
  if (ox <= 0 || oy <= 0 || oz <= 0) iou = 0;
  return iou;
}

void transform_box(const Eigen::Vector3d& center, const Eigen::Vector3d& size, const Eigen::Vector3d& position,
                   const Eigen::Matrix3d& orientation, Eigen::Vector3d& new_center, Eigen::Vector3d& new_size) {
  const double x = center(0), y = center(1), z = center(2);
  const double xw = size(0), yw = size(1), zw = size(2);
  // The corners in the original's order (x, then y, then z from + to -).
  const double sx[8] = {1, 1, 1, 1, -1, -1, -1, -1}, sy[8] = {1, 1, -1, -1, 1, 1, -1, -1},
               sz[8] = {1, -1, 1, -1, 1, -1, 1, -1};
  Eigen::Vector3d lo, hi;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p(x + sx[c] * xw / 2.0, y + sy[c] * yw / 2.0, z + sz[c] * zw / 2.0);
    const Eigen::Vector3d m = orientation * p + position;
    if (c == 0) {
      lo = hi = m;
      continue;
    }
    lo = lo.cwiseMin(m);
    hi = hi.cwiseMax(m);
  }
  new_center = (lo + hi) / 2.0;
  new_size = hi - lo;
}

Detections fuse(const std::vector<Box>& uv, const Detections& db, const Detections& lidar,
                const std::vector<YoloBox>& yolo, const ColorCamera& color, const Config& config, size_t* visual_count) {
  const double th = config.filtering_BBox_IOU_threshold;
  // Step 1: a UV box and a DBSCAN box that are each other's best match, both above the threshold.
  Detections visual;
  for (size_t i = 0; i < uv.size(); ++i) {
    double iou_uv = 0, iou_db = 0;
    const int m = best_overlap(uv[i], db.boxes, iou_uv);
    if (m < 0) continue;
    const Box& d = db.boxes[static_cast<size_t>(m)];
    if (best_overlap(d, uv, iou_db) != static_cast<int>(i) || !(iou_uv > th) || !(iou_db > th)) continue;
    visual.boxes.push_back(merged(std::min(uv[i].x - uv[i].x_width / 2, d.x - d.x_width / 2),
                                  std::max(uv[i].x + uv[i].x_width / 2, d.x + d.x_width / 2),
                                  std::min(uv[i].y - uv[i].y_width / 2, d.y - d.y_width / 2),
                                  std::max(uv[i].y + uv[i].y_width / 2, d.y + d.y_width / 2),
                                  std::min(uv[i].z - uv[i].z_width / 2, d.z - d.z_width / 2),
                                  std::max(uv[i].z + uv[i].z_width / 2, d.z + d.z_width / 2)));
    visual.clusters.push_back(db.clusters[static_cast<size_t>(m)]);
    visual.centers.push_back(db.centers[static_cast<size_t>(m)]);
  }
  if (visual_count) *visual_count = visual.boxes.size();
  // Steps 2-4: each visual box with the LiDAR boxes it overlaps (bottoms aligned), then the
  // LiDAR boxes no visual box took.
  Detections out;
  std::vector<bool> lidar_done(lidar.boxes.size(), false), visual_done(visual.boxes.size(), false);
  for (size_t i = 0; i < visual.boxes.size(); ++i) {
    if (visual_done[i]) continue;
    const Box& v = visual.boxes[i];
    std::vector<size_t> over_l, over_v;
    for (size_t j = 0; j < lidar.boxes.size(); ++j) {
      if (lidar_done[j]) continue;
      if (!(box_iou(v, lidar.boxes[j], true) > th)) continue;
      over_l.push_back(j);
      for (size_t k = 0; k < visual.boxes.size(); ++k) {
        if (visual_done[i] || i == k) continue;
        if (box_iou(visual.boxes[k], lidar.boxes[j], true) > th) over_v.push_back(k);
      }
    }
    if (over_l.empty()) {
      out.boxes.push_back(v);
      out.clusters.push_back(visual.clusters[i]);
      out.centers.push_back(visual.centers[i]);
      visual_done[i] = true;
      continue;
    }
    auto cloud = std::make_shared<Points>(*visual.clusters[i]);
    double xmax = v.x + v.x_width / 2, xmin = v.x - v.x_width / 2, ymax = v.y + v.y_width / 2,
           ymin = v.y - v.y_width / 2, zmax = v.z + v.z_width / 2, zmin = v.z - v.z_width / 2;
    const auto grow = [&](const Box& b, const Points& pts) {
      xmax = std::max(xmax, b.x + b.x_width / 2);
      xmin = std::min(xmin, b.x - b.x_width / 2);
      ymax = std::max(ymax, b.y + b.y_width / 2);
      ymin = std::min(ymin, b.y - b.y_width / 2);
      zmax = std::max(zmax, b.z + b.z_width / 2);
      zmin = std::min(zmin, b.z - b.z_width / 2);
      cloud->insert(cloud->end(), pts.begin(), pts.end());
    };
    for (const size_t j : over_l) {
      grow(lidar.boxes[j], *lidar.clusters[j]);
      lidar_done[j] = true;
    }
    for (const size_t k : over_v) {
      grow(visual.boxes[k], *visual.clusters[k]);
      visual_done[k] = true;
    }
    out.boxes.push_back(merged(xmin, xmax, ymin, ymax, zmin, zmax));
    out.centers.push_back(cloud_center(*cloud));
    out.clusters.push_back(std::move(cloud));
    visual_done[i] = true;
  }
  for (size_t j = 0; j < lidar.boxes.size(); ++j) {
    if (lidar_done[j]) continue;
    out.boxes.push_back(lidar.boxes[j]);
    out.clusters.push_back(lidar.clusters[j]);
    out.centers.push_back(lidar.centers[j]);
  }
  if (yolo.empty()) return out;
  return apply_yolo(std::move(out), yolo, color);
}

}  // namespace storm::detector::lvdot
