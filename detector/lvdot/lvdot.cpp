#include "detector/lvdot/lvdot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Geometry>

#include "detector/lvdot/preprocess.hpp"

namespace storm::detector::lvdot {

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

Lvdot::Lvdot(const Config& config, Use use) : config_(config), use_(use), rng_(config.random_seed) {
  config_.validate();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) body_to_lidar_(r, c) = config_.body_to_lidar[static_cast<size_t>(r * 4 + c)];
}

// The camera's messages, as the original keeps the latest of each: the depth image (16 bits, as
// the driver sends it: metres rounded to depth units) with its pose, and YOLO's boxes as its node
// publishes them (the top-left corner truncated to a pixel, the size). One pinhole gives depth and
// colour here, so the colour camera is the depth camera.
void Lvdot::take_camera(const CameraObservation& cam) {
  if (use_.depth) {
    depth_.width = cam.width;
    depth_.height = cam.height;
    depth_.fx = cam.fx;
    depth_.fy = cam.fy;
    depth_.cx = cam.cx;
    depth_.cy = cam.cy;
    depth_.data.resize(cam.depth.size());
    for (size_t i = 0; i < cam.depth.size(); ++i) {
      // round half away from zero, as lround; a hole (0), NaN or a negative depth is 0
      const double mm = static_cast<double>(cam.depth[i]) * config_.depth_scale_factor + 0.5;
      depth_.data[i] = mm >= 1.0 ? static_cast<uint16_t>(std::min(mm, 65535.0)) : uint16_t{0};
    }
    camera_.position = cam.T_world_camera.translation();
    camera_.orientation = cam.T_world_camera.linear();
  }
  if (use_.yolo) {
    yolo_.clear();
    for (const auto& b : cam.people)
      yolo_.push_back({std::trunc(static_cast<double>(b.u0)), std::trunc(static_cast<double>(b.v0)),
                       std::abs(static_cast<double>(b.u1) - static_cast<double>(b.u0)),
                       std::abs(static_cast<double>(b.v1) - static_cast<double>(b.v0))});
    color_.fx = cam.fx;
    color_.fy = cam.fy;
    color_.cx = cam.cx;
    color_.cy = cam.cy;
    color_.pose.position = cam.T_world_camera.translation();
    color_.pose.orientation = cam.T_world_camera.linear();
  }
}

// One tick of the four timers, in their firing order. The depth branch and the LiDAR DBSCAN give
// the same result on every tick of a scan (same image, cloud and pose), so they run on its first
// tick and the others reuse it.
void Lvdot::tick(bool first_of_scan) {
  // detectionCB
  const auto t0 = Clock::now();
  if (first_of_scan) {
    static const DepthImage kNone;
    depth_detector_.detect(use_.depth ? depth_ : kNone, camera_, robot_, config_);
  }
  const auto t1 = Clock::now();
  const DepthOutput& depth = depth_detector_.output();
  size_t visual = 0;
  filtered_ = fuse(depth.uv, depth.db, lidar_detector_.detections(), yolo_, color_, config_, &visual);
  ++activity_.ticks;
  activity_.dbscan_bboxes += depth.db.boxes.size();
  activity_.uv_bboxes += depth.uv.size();
  activity_.visual_bboxes += visual;
  activity_.lidar_bboxes += lidar_detector_.detections().boxes.size();
  new_detect_ = true;
  // lidarDetectionCB
  const auto t2 = Clock::now();
  if (has_cloud_ && first_of_scan) lidar_detector_.detect(cloud_, config_);
  const auto t3 = Clock::now();
  // trackingCB
  tracker_.step(filtered_, robot_, new_detect_, config_);
  new_detect_ = false;
  // classificationCB
  dynamic_ = classifier_.classify(tracker_.tracks(), config_);
  const auto t4 = Clock::now();
  times_.mos += ms(t0, t1);
  times_.clustering += ms(t2, t3);
  times_.fusion += ms(t1, t2) + ms(t3, t4);
}

std::vector<detector::Track> Lvdot::process(const Frame& frame) {
  times_ = {};
  if (std::string why = frame_problem(frame, last_stamp_); !why.empty()) {
    ++warnings_.rejected_frames;
    warnings_.last = std::move(why);
    return {};
  }
  last_stamp_ = frame.stamp;
  const auto t0 = Clock::now();
  take_scan(frame);
  if (frame.camera) take_camera(*frame.camera);
  const auto t1 = Clock::now();
  // The timers: every tick of the time_step clock in (previous stamp, stamp]; the first scan
  // gets the ticks of one 10 Hz period.
  int n = config_.ticks;
  if (n <= 0) {
    if (std::isnan(next_tick_)) next_tick_ = (frame.stamp - 0.1) + config_.time_step;
    n = 0;
    while (next_tick_ <= frame.stamp + 1e-9) {
      ++n;
      next_tick_ += config_.time_step;
    }
  }
  for (int k = 0; k < n; ++k) tick(k == 0);
  // visCB's publishLidarClusters: srand(cluster_id) and three draws per cluster on every tick;
  // the last tick's last cluster leaves the generator where the next scan's thinning finds it.
  if (config_.visualisation_reseeds_rand && n > 0 && lidar_detector_.last_cluster_id() > 0) {
    rng_.reseed(static_cast<uint32_t>(lidar_detector_.last_cluster_id()));
    for (int d = 0; d < 3; ++d) (void)rng_.next();
  }
  std::vector<detector::Track> out;
  for (const auto& d : dynamic_) {
    const Box& b = d.box;
    const double v[] = {b.x, b.y, b.z, b.Vx, b.Vy, b.x_width, b.y_width, b.z_width};
    if (!std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); })) continue;
    detector::Track t;
    t.id = d.id;
    t.position = {b.x, b.y, b.z};
    t.velocity = {b.Vx, b.Vy, 0.0};
    t.box_min = {b.x - b.x_width / 2, b.y - b.y_width / 2, b.z - b.z_width / 2};
    t.box_max = {b.x + b.x_width / 2, b.y + b.y_width / 2, b.z + b.z_width / 2};
    out.push_back(t);
  }
  times_.preprocess = ms(t0, t1);  // the ticks' stages are added up in tick()
  return out;
}

// The LiDAR callback with its pose (lidarPoseCB): the scan in the LiDAR frame at its stamp,
// finite points in the driver's order, de-skewed through the frame's poses when the sensor moves
// (a driver's or odometry's undistortion); moved with the stored pose; then this scan's pose
// stored.
void Lvdot::take_scan(const Frame& frame) {
  const Pose T_sw = frame.T_world_sensor.inverse();
  const bool moves = track_moves(frame.sensor_poses) && frame.sensor_poses.dt > 0;
  std::vector<Eigen::Vector3f> scan;
  scan.reserve(frame.points.size());
  for (const FramePoint& p : frame.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++warnings_.dropped_points;
      continue;
    }
    if (moves) {  // as deskew() does it, then back into the sensor frame at the stamp
      const Vec3 v = T_sw * (pose_at_point(frame, p) * Vec3(p.x, p.y, p.z));
      scan.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
    } else {
      scan.emplace_back(p.x, p.y, p.z);
    }
  }
  // The pose message: the body, T_world_lidar * body_to_lidar^-1, as a position and a quaternion.
  const Eigen::Matrix4d T_wb = frame.T_world_sensor.matrix() * body_to_lidar_.inverse();
  const Eigen::Quaterniond q_msg(Eigen::Matrix3d(T_wb.block<3, 3>(0, 0)));
  if (!has_cloud_) {  // before the first callback the original's stored pose is unset: this scan's
    const Eigen::Matrix4d T_wl = T_wb * body_to_lidar_;
    lidar_.position = T_wl.block<3, 1>(0, 3);
    lidar_.orientation = T_wl.block<3, 3>(0, 0);
  }
  // lidarPoseCB: the cloud with the stored pose, then this scan's pose stored.
  cloud_ = preprocess_cloud(scan, lidar_, config_, rng_);
  has_cloud_ = true;
  const Eigen::Matrix3d rot = Eigen::Quaterniond(q_msg.w(), q_msg.x(), q_msg.y(), q_msg.z()).toRotationMatrix();
  Eigen::Matrix4d map2body = Eigen::Matrix4d::Zero();
  map2body.block<3, 3>(0, 0) = rot;
  map2body.block<3, 1>(0, 3) = T_wb.block<3, 1>(0, 3);
  map2body(3, 3) = 1.0;
  const Eigen::Matrix4d lidar_pose = map2body * body_to_lidar_;
  robot_ = T_wb.block<3, 1>(0, 3);
  lidar_.position = lidar_pose.block<3, 1>(0, 3);
  lidar_.orientation = lidar_pose.block<3, 3>(0, 0);
}

}  // namespace storm::detector::lvdot
