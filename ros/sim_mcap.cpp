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
    TransformMessage x;
    x.stamp = odom.stamp, x.parent = w.o.world_frame, x.child = "base_link";
    x.translation = odom.position, x.rotation = odom.orientation;
    w.topics.write("/tf", "tf2_msgs/TFMessage", odom.stamp, encode_tf({x}));
  }
  const TruthMessage truth = truth_message(scan, w.o.world_frame);
  w.topics.write("/storm/truth", kTruthType, scan.stamp, encode_truth(truth, seq));
  w.topics.write("/storm/truth_markers", "visualization_msgs/MarkerArray", scan.stamp,
                 encode_marker_array(truth_marker_specs(truth.objects, truth.names), scan.stamp, w.o.world_frame));
}

void SimMcapWriter::write_camera(const sim::CameraFrame& f) {
  Impl& w = *impl_;
  const CameraMessages m = camera_messages(f);
  w.topics.write("/camera/depth/image_rect_raw", "sensor_msgs/Image", f.stamp, m.depth);
  w.topics.write("/camera/depth/camera_info", "sensor_msgs/CameraInfo", f.stamp, m.info);
  w.topics.write("/camera/color/image_raw", "sensor_msgs/Image", f.stamp, m.grey);
  w.topics.write("/storm/camera_instances", "sensor_msgs/Image", f.stamp, m.instances);
  w.topics.write("/tf", "tf2_msgs/TFMessage", f.stamp,
                 encode_tf({transform(f.stamp, w.o.world_frame, kCameraFrame, f.T_world_camera, static_cast<uint32_t>(f.index))}));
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
