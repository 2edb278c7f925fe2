// storm_node: any built-in detector live on ROS 1 topics (ros/README.md).
//   subscribes  ~cloud_topic (/livox/lidar): sensor_msgs/PointCloud2 (any per-point time field) or
//               livox_ros_driver2/CustomMsg; ~odom_topic (/odom): nav_msgs/Odometry (not with ~static)
//   publishes   ~detections (storm_sil/Detections), ~markers (visualization_msgs/MarkerArray),
//               ~poses (geometry_msgs/PoseArray), ~dynamic_points (sensor_msgs/PointCloud2, world frame)
//   parameters  ~detector (storm-ng), ~config (a detector YAML file, detector/README.md; empty: the
//               defaults), ~static (false), ~world_frame (world), ~max_pending (50 scans waiting
//               for odometry)
// A scan waits until odometry covers it (its last point's time); one that odometry never will
// cover (older than the first odometry message) is dropped and counted.
#include <chrono>
#include <csignal>
#include <deque>

#include <fmt/format.h>
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <topic_tools/shape_shifter.h>

#include "harness/detector_config.hpp"
#include "ros/clouds.hpp"
#include "ros/bag_writer.hpp"
#include "ros/markers.hpp"
#include "ros/scan_frames.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

namespace storm::rosio {
namespace {

class StormNode {
 public:
  explicit StormNode(ros::NodeHandle& pn);
  void on_cloud(const topic_tools::ShapeShifter::ConstPtr& msg);
  void on_odom(const nav_msgs::Odometry::ConstPtr& msg);
  void report() const;

 private:
  void drain();
  void process(const Cloud& cloud, const ScanTimes& times);
  void publish(const detector::Frame& frame, const std::vector<detector::Track>& tracks);

  std::string detector_name_, world_frame_;
  bool static_ = false;
  size_t max_pending_ = 50;
  std::unique_ptr<detector::Detector> detector_;
  PoseSeries poses_;
  std::deque<Cloud> pending_;
  std::optional<MsgDefinitions> custom_;
  std::string custom_md5_;
  ros::Subscriber cloud_sub_, odom_sub_;
  ros::Publisher markers_pub_, poses_pub_, points_pub_, detections_pub_;
  topic_tools::ShapeShifter detections_shape_;
  uint32_t seq_ = 0;
  size_t processed_ = 0, dropped_ = 0, undecodable_ = 0;
  double total_ms_ = 0;
  bool described_ = false;
};

StormNode::StormNode(ros::NodeHandle& pn) {
  std::string config, cloud_topic, odom_topic;
  int max_pending = 50;
  pn.param<std::string>("detector", detector_name_, "storm-ng");
  pn.param<std::string>("config", config, "");
  pn.param<std::string>("cloud_topic", cloud_topic, "/livox/lidar");
  pn.param<std::string>("odom_topic", odom_topic, "/odom");
  pn.param<std::string>("world_frame", world_frame_, "world");
  pn.param("static", static_, false);
  pn.param("max_pending", max_pending, 50);
  max_pending_ = static_cast<size_t>(std::max(1, max_pending));
  const auto cfg = config.empty() ? detector::default_config(detector_name_)
                                  : harness::load_detector_config(config, detector_name_);
  detector_ = detector::make_detector(detector_name_, cfg);
  const auto& defs = MsgDefinitions::shipped(kDetectionsType);
  detections_shape_.morph(defs.md5(), kDetectionsType, defs.full_text(), "");
  detections_pub_ = detections_shape_.advertise(pn, "detections", 100);
  markers_pub_ = pn.advertise<visualization_msgs::MarkerArray>("markers", 100);
  poses_pub_ = pn.advertise<geometry_msgs::PoseArray>("poses", 100);
  points_pub_ = pn.advertise<sensor_msgs::PointCloud2>("dynamic_points", 10);
  ros::NodeHandle nh;
  cloud_sub_ = nh.subscribe<topic_tools::ShapeShifter>(cloud_topic, 200, &StormNode::on_cloud, this);
  if (!static_) odom_sub_ = nh.subscribe<nav_msgs::Odometry>(odom_topic, 2000, &StormNode::on_odom, this);
  ROS_INFO("storm_node: %s (%s) on %s, poses from %s", detector_name_.c_str(), config.empty() ? "defaults" : config.c_str(),
           cloud_topic.c_str(), static_ ? "nowhere (~static: at rest at the origin)" : odom_topic.c_str());
}

void StormNode::on_cloud(const topic_tools::ShapeShifter::ConstPtr& msg) {
  std::vector<uint8_t> bytes(msg->size());
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  msg->write(out);
  try {
    Cloud c;
    if (msg->getDataType() == kLivoxCustomType) {
      if (!custom_ || custom_md5_ != msg->getMD5Sum()) {
        custom_.emplace(MsgDefinitions::parse(msg->getDataType(), msg->getMessageDefinition()));
        custom_md5_ = msg->getMD5Sum();
      }
      c = decode_livox_custom(*custom_, bytes.data(), bytes.size());
    } else if (msg->getDataType() == "sensor_msgs/PointCloud2") {
      c = decode_pointcloud2(bytes.data(), bytes.size());
    } else {
      ROS_ERROR_THROTTLE(5, "storm_node: the cloud topic carries %s; allowed sensor_msgs/PointCloud2, %s",
                         msg->getDataType().c_str(), kLivoxCustomType);
      ++undecodable_;
      return;
    }
    if (!described_) {
      ROS_INFO("storm_node: %s", describe_time(c).c_str());
      described_ = true;
    }
    pending_.push_back(std::move(c));
  } catch (const std::exception& e) {
    ++undecodable_;
    ROS_ERROR_THROTTLE(5, "storm_node: a scan does not decode: %s", e.what());
    return;
  }
  drain();
}

void StormNode::on_odom(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& p = msg->pose.pose.position;
  const auto& q = msg->pose.pose.orientation;
  detector::Pose T = detector::Pose::Identity();
  T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x, p.y, p.z);
  const auto& v = msg->twist.twist.linear;
  if (!poses_.add(msg->header.stamp.toSec(), T, {v.x, v.y, v.z}))
    ROS_WARN_THROTTLE(5, "storm_node: odometry stamp %.6f s is not after the last one; left out", msg->header.stamp.toSec());
  drain();
}

void StormNode::drain() {
  while (!pending_.empty()) {
    double t_start = 0, stamp = 0;
    frame_times(pending_.front(), t_start, stamp);
    if (!static_) {
      if (poses_.empty() || !poses_.covers(poses_.first(), stamp)) {  // not yet: wait for odometry up to the stamp
        if (pending_.size() <= max_pending_) return;  // wait for odometry
        ROS_WARN_THROTTLE(5, "storm_node: no odometry up to %.6f s after %zu scans waiting; dropping the oldest", stamp, pending_.size());
        ++dropped_;
        pending_.pop_front();
        continue;
      }
      if (!poses_.covers(t_start, stamp)) {
        ++dropped_;
        pending_.pop_front();
        continue;
      }
    }
    process(pending_.front(), {t_start, stamp});
    pending_.pop_front();
  }
}

void StormNode::process(const Cloud& cloud, const ScanTimes& times) {
  const auto t0 = std::chrono::steady_clock::now();
  const detector::Frame frame = make_frame(cloud, static_ ? nullptr : &poses_, &times);
  const auto tracks = detector_->process(frame);
  total_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++processed_;
  publish(frame, tracks);
}

void StormNode::publish(const detector::Frame& frame, const std::vector<detector::Track>& tracks) {
  const ros::Time stamp = ros_time(frame.stamp);
  DetectionsMessage m;
  m.stamp = frame.stamp;
  m.frame_id = world_frame_;
  m.detector = detector_name_;
  m.tracks = tracks;
  auto bytes = encode_detections(m, seq_++);
  topic_tools::ShapeShifter shape = detections_shape_;
  ros::serialization::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
  shape.read(in);
  detections_pub_.publish(shape);
  markers_pub_.publish(track_markers(tracks, ros_name(detector_name_), detector_colour(0), stamp, world_frame_));
  geometry_msgs::PoseArray poses;
  poses.header.stamp = stamp;
  poses.header.frame_id = world_frame_;
  for (const auto& t : tracks) {
    geometry_msgs::Pose p;
    p.position.x = t.position.x(), p.position.y = t.position.y(), p.position.z = t.position.z();
    p.orientation.w = 1;
    poses.poses.push_back(p);
  }
  poses_pub_.publish(poses);
  if (points_pub_.getNumSubscribers() == 0) return;
  const auto insight = detector_->insight();
  sensor_msgs::PointCloud2 pc;
  pc.header = poses.header;
  pc.height = 1;
  pc.width = static_cast<uint32_t>(insight.dynamic_points.size());
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<uint32_t>(4 * pc.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    pc.fields.push_back(f);
  }
  pc.point_step = 12;
  pc.row_step = 12 * pc.width;
  pc.is_dense = true;
  pc.data.resize(pc.row_step);
  for (size_t i = 0; i < insight.dynamic_points.size(); ++i) {
    const float xyz[3] = {static_cast<float>(insight.dynamic_points[i].x()), static_cast<float>(insight.dynamic_points[i].y()),
                          static_cast<float>(insight.dynamic_points[i].z())};
    std::memcpy(pc.data.data() + 12 * i, xyz, 12);
  }
  points_pub_.publish(pc);
}

void StormNode::report() const {
  ROS_INFO("storm_node: %zu scans processed (%.2f ms each), %zu dropped without odometry, %zu did not decode, %zu waiting",
           processed_, processed_ ? total_ms_ / static_cast<double>(processed_) : 0.0, dropped_, undecodable_, pending_.size());
}

}  // namespace
}  // namespace storm::rosio

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  // Our own SIGINT / SIGTERM handler: roscpp's shuts rosconsole down with the node, and the report
  // of how many scans were processed (the one line a user reads on Ctrl-C) was never printed.
  ros::init(argc, argv, "storm_node", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  ros::NodeHandle pn("~");
  try {
    storm::rosio::StormNode node(pn);
    while (!g_stop && ros::ok()) ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
    node.report();
    ros::shutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("storm_node: %s", e.what());
    return 2;
  }
  return 0;
}
