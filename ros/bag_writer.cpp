#include "ros/bag_writer.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <topic_tools/shape_shifter.h>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "ros/clouds.hpp"
#include "ros/markers.hpp"
#include "ros/sim_messages.hpp"
#include "ros/storm_msgs.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;

namespace {

// A message we serialised ourselves, written with its type's MD5 and definition.
void write_raw(rosbag::Bag& bag, const std::string& topic, double t, const std::string& type, const std::string& md5,
               const std::string& definition, std::vector<uint8_t> bytes) {
  topic_tools::ShapeShifter ss;
  ss.morph(md5, type, definition, "");
  ros::serialization::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ss.read(in);
  bag.write(topic, ros_time(t), ss);
}

void write_shipped(rosbag::Bag& bag, const std::string& topic, double t, const std::string& type,
                   std::vector<uint8_t> bytes) {
  const auto& defs = MsgDefinitions::shipped(type);
  write_raw(bag, topic, t, type, defs.md5(), defs.full_text(), std::move(bytes));
}

geometry_msgs::Pose pose_msg(const detector::Pose& T) {
  geometry_msgs::Pose p;
  p.position.x = T.translation().x(), p.position.y = T.translation().y(), p.position.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  p.orientation.x = q.x(), p.orientation.y = q.y(), p.orientation.z = q.z(), p.orientation.w = q.w();
  return p;
}

fs::path temporary_name(const fs::path& file) { return file.parent_path() / ("." + file.filename().string() + ".tmp"); }

void open_for_writing(rosbag::Bag& bag, const fs::path& tmp, const fs::path& file) {
  try {
    bag.open(tmp.string(), rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw common::OutputError(fmt::format("{}: cannot write the bag: {}", file.string(), e.what()));
  }
}

}  // namespace


struct SimBagWriter::Impl {
  fs::path file, tmp;
  SimBagOptions o;
  rosbag::Bag bag;
  uint32_t seq = 0;
  bool done = false;
};

SimBagWriter::SimBagWriter(fs::path file, SimBagOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->file = std::move(file);
  impl_->tmp = temporary_name(impl_->file);
  impl_->o = std::move(options);
  if (!impl_->file.parent_path().empty()) common::ensure_writable_dir(impl_->file.parent_path());
  open_for_writing(impl_->bag, impl_->tmp, impl_->file);
}

SimBagWriter::~SimBagWriter() {
  if (impl_ && !impl_->done) {
    try {
      impl_->bag.close();
    } catch (...) {
    }
    std::error_code ec;
    fs::remove(impl_->tmp, ec);
  }
}

void SimBagWriter::write(const sim::Scan& scan) {
  Impl& w = *impl_;
  const uint32_t seq = w.seq++;
  const std::vector<LivoxPoint> points = livox_points(scan);
  if (w.o.livox_custom)
    write_shipped(w.bag, "/livox/lidar", scan.stamp, kLivoxCustomType,
                  encode_livox_custom(scan.t_start, seq, w.o.sensor_frame, points));
  else
    write_raw(w.bag, "/livox/lidar", scan.stamp, "sensor_msgs/PointCloud2",
              ros::message_traits::MD5Sum<sensor_msgs::PointCloud2>::value(),
              ros::message_traits::Definition<sensor_msgs::PointCloud2>::value(),
              encode_livox_pointcloud2(scan.t_start, seq, w.o.sensor_frame, points));
  // Odometry (the estimate where the scenario has one) every 10th pose sample and at the stamp.
  for (const auto& o : odometry_samples(scan, w.o.world_frame, w.o.sensor_frame)) {
    nav_msgs::Odometry odom;
    odom.header.stamp = ros_time(o.stamp);
    odom.header.frame_id = o.frame_id;
    odom.child_frame_id = o.child_frame_id;
    odom.pose.pose.position.x = o.position.x(), odom.pose.pose.position.y = o.position.y();
    odom.pose.pose.position.z = o.position.z();
    const auto& q = o.orientation;
    odom.pose.pose.orientation.x = q.x(), odom.pose.pose.orientation.y = q.y(), odom.pose.pose.orientation.z = q.z();
    odom.pose.pose.orientation.w = q.w();
    const auto &v = o.v_body, &om = o.w_body;
    odom.twist.twist.linear.x = v.x(), odom.twist.twist.linear.y = v.y(), odom.twist.twist.linear.z = v.z();
    odom.twist.twist.angular.x = om.x(), odom.twist.twist.angular.y = om.y(), odom.twist.twist.angular.z = om.z();
    w.bag.write("/odom", odom.header.stamp, odom);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped x;
    x.header = odom.header;
    x.child_frame_id = w.o.sensor_frame;
    x.transform.translation.x = odom.pose.pose.position.x;
    x.transform.translation.y = odom.pose.pose.position.y;
    x.transform.translation.z = odom.pose.pose.position.z;
    x.transform.rotation = odom.pose.pose.orientation;
    tf.transforms.push_back(x);
    w.bag.write("/tf", odom.header.stamp, tf);
  }
  const TruthMessage truth = truth_message(scan, w.o.world_frame);
  write_shipped(w.bag, "/storm/truth", scan.stamp, kTruthType, encode_truth(truth, seq));
  w.bag.write("/storm/truth_markers", ros_time(scan.stamp),
              truth_markers(truth.objects, truth.names, ros_time(scan.stamp), w.o.world_frame));
}

void SimBagWriter::write_camera(const sim::CameraFrame& f) {
  Impl& w = *impl_;
  const auto& k = f.intrinsics;
  std_msgs::Header h;
  h.stamp = ros_time(f.stamp);
  h.seq = static_cast<uint32_t>(f.index);
  h.frame_id = "camera_depth_optical_frame";
  const auto image = [&](const std::string& encoding, uint32_t bytes_per_pixel) {
    sensor_msgs::Image m;
    m.header = h;
    m.height = static_cast<uint32_t>(k.height);
    m.width = static_cast<uint32_t>(k.width);
    m.encoding = encoding;
    m.is_bigendian = 0;
    m.step = m.width * bytes_per_pixel;
    m.data.resize(static_cast<size_t>(m.step) * m.height);
    return m;
  };
  sensor_msgs::Image depth = image("16UC1", 2), inst = image("16UC1", 2), grey = image("mono8", 1);
  for (size_t i = 0; i < f.depth.size(); ++i) {
    const auto mm = static_cast<uint16_t>(std::clamp(std::lround(f.depth[i] * 1000.0), 0L, 65535L));
    depth.data[2 * i] = static_cast<uint8_t>(mm & 0xff), depth.data[2 * i + 1] = static_cast<uint8_t>(mm >> 8);
    inst.data[2 * i] = static_cast<uint8_t>(f.instance[i] & 0xff);
    inst.data[2 * i + 1] = static_cast<uint8_t>(f.instance[i] >> 8);
    grey.data[i] = f.shade[i];
  }
  sensor_msgs::CameraInfo info;
  info.header = h;
  info.height = depth.height, info.width = depth.width;
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  w.bag.write("/camera/depth/image_rect_raw", h.stamp, depth);
  w.bag.write("/camera/depth/camera_info", h.stamp, info);
  w.bag.write("/camera/color/image_raw", h.stamp, grey);
  w.bag.write("/storm/camera_instances", h.stamp, inst);
  // The true camera pose at its stamp, as a transform from the world frame.
  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped x;
  x.header = h;
  x.header.frame_id = w.o.world_frame;
  x.child_frame_id = h.frame_id;
  const auto p = pose_msg(f.T_world_camera);
  x.transform.translation.x = p.position.x, x.transform.translation.y = p.position.y;
  x.transform.translation.z = p.position.z;
  x.transform.rotation = p.orientation;
  tf.transforms.push_back(x);
  w.bag.write("/tf", h.stamp, tf);
}

void SimBagWriter::finish() {
  Impl& w = *impl_;
  w.bag.close();
  std::error_code ec;
  fs::rename(w.tmp, w.file, ec);
  if (ec) throw common::OutputError(fmt::format("{}: cannot rename the finished bag into place: {}", w.file.string(), ec.message()));
  w.done = true;
}

void write_detections_bag(const fs::path& file, const harness::RunResult& result) {
  const fs::path tmp = temporary_name(file);
  {
    rosbag::Bag bag;
    open_for_writing(bag, tmp, file);
    for (size_t d = 0; d < result.detectors.size(); ++d) {
      const auto& det = result.detectors[d];
      const std::string ns = ros_name(det.name);
      uint32_t seq = 0;
      for (const auto& f : det.detections) {
        DetectionsMessage m;
        m.stamp = f.stamp;
        m.detector = det.name;
        m.tracks = f.tracks;
        write_shipped(bag, "/storm/" + ns + "/detections", f.stamp, kDetectionsType, encode_detections(m, seq++));
        bag.write("/storm/" + ns + "/markers", ros_time(f.stamp),
                  track_markers(f.tracks, ns, detector_colour(d), ros_time(f.stamp), "world"));
      }
    }
    bag.close();
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw common::OutputError(fmt::format("{}: cannot rename the bag into place: {}", file.string(), ec.message()));
}

}  // namespace storm::rosio
