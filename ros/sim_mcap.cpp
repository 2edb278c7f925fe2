#include "ros/sim_mcap.hpp"

#include <algorithm>
#include <cmath>

#include "ros/clouds.hpp"
#include "ros/marker_specs.hpp"
#include "ros/mcap_writer.hpp"
#include "ros/pose_msgs.hpp"
#include "ros/sim_messages.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;

namespace {

// sensor_msgs/Image, ROS 1 bytes.
std::vector<uint8_t> image(double stamp, uint32_t seq, const std::string& frame, uint32_t w, uint32_t h,
                           const std::string& encoding, uint32_t bytes_per_pixel, const std::vector<uint8_t>& data) {
  WireWriter out;
  write_header(out, seq, stamp, frame);
  out.put(h), out.put(w);
  out.string(encoding);
  out.put(uint8_t{0});
  out.put(w * bytes_per_pixel);
  out.put(static_cast<uint32_t>(data.size()));
  out.bytes(data.data(), data.size());
  return out.take();
}

// sensor_msgs/CameraInfo of a pinhole camera without distortion, ROS 1 bytes.
std::vector<uint8_t> camera_info(double stamp, uint32_t seq, const std::string& frame, const sim::CameraFrame& f) {
  const auto& k = f.intrinsics;
  WireWriter out;
  write_header(out, seq, stamp, frame);
  out.put(static_cast<uint32_t>(k.height)), out.put(static_cast<uint32_t>(k.width));
  out.string("plumb_bob");
  out.put(uint32_t{5});
  for (int i = 0; i < 5; ++i) out.put(0.0);
  for (double v : {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}) out.put(v);
  for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) out.put(v);
  for (double v : {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0}) out.put(v);
  out.put(uint32_t{0}), out.put(uint32_t{0});                                      // binning
  out.put(uint32_t{0}), out.put(uint32_t{0}), out.put(uint32_t{0}), out.put(uint32_t{0}), out.put(uint8_t{0});  // roi
  return out.take();
}

TransformMessage transform(double t, const std::string& parent, const std::string& child, const detector::Pose& T) {
  TransformMessage x;
  x.stamp = t, x.parent = parent, x.child = child;
  x.translation = T.translation();
  x.rotation = Eigen::Quaterniond(T.linear());
  return x;
}

}  // namespace

struct SimMcapWriter::Impl {
  McapWriter w;
  Ros2Topics topics{w};
  SimBagOptions o;
  uint32_t seq = 0;
  bool static_written = false;
  Impl(fs::path file, SimBagOptions options, const std::string& library) : w(std::move(file), library), o(std::move(options)) {}
};

SimMcapWriter::SimMcapWriter(fs::path file, SimBagOptions options, const std::string& library)
    : impl_(std::make_unique<Impl>(std::move(file), std::move(options), library)) {}

SimMcapWriter::~SimMcapWriter() = default;

void SimMcapWriter::write(const sim::Scan& scan) {
  Impl& w = *impl_;
  const uint32_t seq = w.seq++;
  if (!w.static_written) {  // the LiDAR's mount on the body: the sensor frame is the body frame here
    w.topics.write("/tf_static", "tf2_msgs/TFMessage", scan.t_start,
                   encode_tf({transform(scan.t_start, "base_link", w.o.sensor_frame, detector::Pose::Identity())}));
    w.static_written = true;
  }
  const std::vector<LivoxPoint> points = livox_points(scan);
  if (w.o.livox_custom)
    w.topics.write("/livox/lidar", kLivoxCustomType, scan.stamp, encode_livox_custom(scan.t_start, seq, w.o.sensor_frame, points));
  else
    w.topics.write("/livox/lidar", "sensor_msgs/PointCloud2", scan.stamp,
                   encode_livox_pointcloud2(scan.t_start, seq, w.o.sensor_frame, points));
  // Odometry every 10th pose sample and at the stamp, as the ROS 1 bag has it.
  for (const auto& odom : odometry_samples(scan, w.o.world_frame, w.o.sensor_frame)) {
    w.topics.write("/odom", "nav_msgs/Odometry", odom.stamp, encode_odometry(odom, 0));
    detector::Pose T = detector::Pose::Identity();
    T.linear() = odom.orientation.toRotationMatrix();
    T.translation() = odom.position;
    w.topics.write("/tf", "tf2_msgs/TFMessage", odom.stamp, encode_tf({transform(odom.stamp, w.o.world_frame, "base_link", T)}));
  }
  const TruthMessage truth = truth_message(scan, w.o.world_frame);
  w.topics.write("/storm/truth", kTruthType, scan.stamp, encode_truth(truth, seq));
  w.topics.write("/storm/truth_markers", "visualization_msgs/MarkerArray", scan.stamp,
                 encode_marker_array(truth_marker_specs(truth.objects, truth.names), scan.stamp, w.o.world_frame));
}

void SimMcapWriter::write_camera(const sim::CameraFrame& f) {
  Impl& w = *impl_;
  const auto& k = f.intrinsics;
  const auto seq = static_cast<uint32_t>(f.index);
  const std::string frame = "camera_depth_optical_frame";
  const size_t n = f.depth.size();
  std::vector<uint8_t> depth(2 * n), inst(2 * n), grey(n);
  for (size_t i = 0; i < n; ++i) {
    const auto mm = static_cast<uint16_t>(std::clamp(std::lround(f.depth[i] * 1000.0), 0L, 65535L));
    depth[2 * i] = static_cast<uint8_t>(mm & 0xff), depth[2 * i + 1] = static_cast<uint8_t>(mm >> 8);
    inst[2 * i] = static_cast<uint8_t>(f.instance[i] & 0xff), inst[2 * i + 1] = static_cast<uint8_t>(f.instance[i] >> 8);
    grey[i] = f.shade[i];
  }
  const auto W = static_cast<uint32_t>(k.width), H = static_cast<uint32_t>(k.height);
  w.topics.write("/camera/depth/image_rect_raw", "sensor_msgs/Image", f.stamp, image(f.stamp, seq, frame, W, H, "16UC1", 2, depth));
  w.topics.write("/camera/depth/camera_info", "sensor_msgs/CameraInfo", f.stamp, camera_info(f.stamp, seq, frame, f));
  w.topics.write("/camera/color/image_raw", "sensor_msgs/Image", f.stamp, image(f.stamp, seq, frame, W, H, "mono8", 1, grey));
  w.topics.write("/storm/camera_instances", "sensor_msgs/Image", f.stamp, image(f.stamp, seq, frame, W, H, "16UC1", 2, inst));
  w.topics.write("/tf", "tf2_msgs/TFMessage", f.stamp, encode_tf({transform(f.stamp, w.o.world_frame, frame, f.T_world_camera)}));
}

void SimMcapWriter::finish() { impl_->w.finish(); }

void write_detections_mcap(const fs::path& file, const harness::RunResult& result, const std::string& library) {
  McapWriter w(file, library);
  Ros2Topics topics(w);
  for (size_t d = 0; d < result.detectors.size(); ++d) {
    const auto& det = result.detectors[d];
    const std::string ns = ros_name(det.name);
    uint32_t seq = 0;
    for (const auto& f : det.detections) {
      DetectionsMessage m;
      m.stamp = f.stamp, m.detector = det.name, m.tracks = f.tracks;
      topics.write("/storm/" + ns + "/detections", kDetectionsType, f.stamp, encode_detections(m, seq++));
      topics.write("/storm/" + ns + "/markers", "visualization_msgs/MarkerArray", f.stamp,
                   encode_marker_array(track_marker_specs(f.tracks, ns, detector_colour(d)), f.stamp, "world"));
    }
  }
  w.finish();
}

}  // namespace storm::rosio
