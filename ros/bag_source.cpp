#include "ros/bag_source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include "ros/clouds.hpp"
#include "ros/scan_frames.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using harness::InputError;

namespace {

constexpr const char* kPointCloud2 = "sensor_msgs/PointCloud2";

bool is_cloud_type(const std::string& t) { return t == kPointCloud2 || t == kLivoxCustomType; }

std::vector<uint8_t> raw_bytes(const rosbag::MessageInstance& m) {
  std::vector<uint8_t> b(m.size());
  ros::serialization::OStream s(b.data(), static_cast<uint32_t>(b.size()));
  m.write(s);
  return b;
}

// `where` names the message for the error, formatted only when there is one.
template <typename Where>
detector::Pose pose_of(const geometry_msgs::Point& p, const geometry_msgs::Quaternion& q, const Where& where) {
  const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
  if (!(std::abs(quat.norm() - 1) < 1e-3) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    throw InputError(fmt::format("{}: the pose is not finite or its quaternion is not of unit length", where()));
  detector::Pose T = detector::Pose::Identity();
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x, p.y, p.z);
  return T;
}

std::string strip_slash(const std::string& f) { return !f.empty() && f.front() == '/' ? f.substr(1) : f; }

struct Bags {
  std::vector<fs::path> files;
  std::vector<std::unique_ptr<rosbag::Bag>> bags;
  std::vector<std::pair<double, double>> spans;  // bag time of each file's first and last message
  std::map<std::string, const rosbag::ConnectionInfo*> topics;  // topic -> its (first) connection

  // The file a message at bag time t came from, for errors.
  [[nodiscard]] std::string file_of(double t) const {
    for (size_t i = 0; i < files.size(); ++i)
      if (t >= spans[i].first && t <= spans[i].second) return files[i].string();
    return files.front().string();
  }
  [[nodiscard]] std::string listing() const {
    std::string s;
    for (const auto& [t, c] : topics) s += fmt::format("{}  {} ({})", s.empty() ? "" : ",", t, c->datatype);
    return s.empty() ? " none" : s;
  }
  [[nodiscard]] std::vector<std::string> of_type(const std::string& type) const {
    std::vector<std::string> out;
    for (const auto& [t, c] : topics)
      if (c->datatype == type || (type == "cloud" && is_cloud_type(c->datatype))) out.push_back(t);
    return out;
  }
  [[nodiscard]] std::string name() const {
    return files.size() == 1 ? files.front().string() : fmt::format("{} .. {} ({} bags)", files.front().string(),
                                                                     files.back().string(), files.size());
  }
};

void open_bags(Bags& b, const std::vector<fs::path>& files) {
  b.files = files;
  for (const auto& f : files) {
    auto bag = std::make_unique<rosbag::Bag>();
    try {
      bag->open(f.string(), rosbag::bagmode::Read);
      rosbag::View all(*bag);
      for (const auto* c : all.getConnections()) {
        const auto [it, fresh] = b.topics.emplace(c->topic, c);
        if (!fresh && it->second->datatype != c->datatype)
          throw InputError(fmt::format("{}: topic {} carries both {} and {}", f.string(), c->topic,
                                       it->second->datatype, c->datatype));
      }
      b.spans.emplace_back(all.size() ? all.getBeginTime().toSec() : 0, all.size() ? all.getEndTime().toSec() : 0);
    } catch (const rosbag::BagException& e) {
      const std::string why = e.what();
      const bool cut = why.find("reading from file") != std::string::npos || why.find("ndex") != std::string::npos;
      throw InputError(fmt::format("{}: not a readable ROS 1 bag ({}){}", f.string(), why,
                                   cut ? "; it looks cut short or still being recorded: `rosbag reindex` may recover it"
                                       : ""));
    }
    b.bags.push_back(std::move(bag));
  }
}

// The one topic of `type` the user named or the bags hold; `flag` names the option that picks it.
std::string pick_topic(const Bags& b, const std::string& named, const std::string& type, const char* what,
                       const char* flag, bool required) {
  if (!named.empty()) {
    const auto it = b.topics.find(named);
    if (it == b.topics.end())
      throw InputError(fmt::format("{}: no topic {} ({}); the bag has:{}", b.name(), named, flag, b.listing()));
    const bool ok = type == "cloud" ? is_cloud_type(it->second->datatype) : it->second->datatype == type;
    if (!ok)
      throw InputError(fmt::format("{}: topic {} is {}, not {} ({}); the bag has:{}", b.name(), named,
                                   it->second->datatype, what, flag, b.listing()));
    return named;
  }
  const auto all = b.of_type(type);
  if (all.size() == 1) return all.front();
  if (all.empty() && !required) return "";
  throw InputError(fmt::format("{}: {} {} topics; name one with {}. The bag has:{}", b.name(),
                               all.empty() ? "no" : std::to_string(all.size()), what, flag, b.listing()));
}

// Every pose message of the chosen source, in stamp order (stamps going back are an error).
PoseSeries read_odometry(const Bags& b, const std::string& topic) {
  PoseSeries s;
  rosbag::View view;
  for (const auto& bag : b.bags) view.addQuery(*bag, rosbag::TopicQuery(topic));
  for (const rosbag::MessageInstance& m : view) {
    const auto odom = m.instantiate<nav_msgs::Odometry>();
    const auto where = [&] {
      return fmt::format("{}: topic {}, message at {:.6f} s", b.file_of(m.getTime().toSec()), topic,
                         odom ? odom->header.stamp.toSec() : m.getTime().toSec());
    };
    if (!odom) throw InputError(fmt::format("{}: not a nav_msgs/Odometry of this ROS version (MD5 differs)", where()));
    const auto& v = odom->twist.twist.linear;
    const double t = odom->header.stamp.toSec();
    const detector::Vec3 v_body(v.x, v.y, v.z);
    if (!v_body.allFinite()) throw InputError(fmt::format("{}: the twist is not finite", where()));
    if (!s.add(t, pose_of(odom->pose.pose.position, odom->pose.pose.orientation, where), v_body))
      throw InputError(fmt::format("{}: stamps going back: {:.6f} s follows {:.6f} s", where(), t, s.last()));
  }
  if (s.empty()) throw InputError(fmt::format("{}: topic {} has no messages", b.name(), topic));
  return s;
}

PoseSeries read_tf(const Bags& b, const std::string& world, const std::string& sensor) {
  TfTree tree;
  rosbag::View view;
  for (const auto& bag : b.bags) view.addQuery(*bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : view) {
    const auto tf = m.instantiate<tf2_msgs::TFMessage>();
    const auto where = [&] {
      return fmt::format("{}: topic {}, message at {:.6f} s", b.file_of(m.getTime().toSec()), m.getTopic(),
                         m.getTime().toSec());
    };
    if (!tf) throw InputError(fmt::format("{}: not a tf2_msgs/TFMessage", where()));
    for (const auto& x : tf->transforms) {
      const auto& r = x.transform.rotation;
      const auto& p = x.transform.translation;
      geometry_msgs::Point pt;
      pt.x = p.x, pt.y = p.y, pt.z = p.z;
      const double t = x.header.stamp.toSec();
      if (!tree.add(strip_slash(x.header.frame_id), strip_slash(x.child_frame_id), t, pose_of(pt, r, where),
                    m.getTopic() == "/tf_static"))
        throw InputError(fmt::format("{}: stamps going back on {} -> {} at {:.6f} s", where(), x.header.frame_id,
                                     x.child_frame_id, t));
    }
  }
  try {
    return tree.chain(world, sensor);
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("{}: --frames {},{}: {}", b.name(), world, sensor, e.what()));
  }
}

std::vector<TruthMessage> read_truth(const Bags& b, const std::string& topic) {
  std::vector<TruthMessage> out;
  if (topic.empty()) return out;
  const std::string ours = MsgDefinitions::shipped(kTruthType).md5();
  if (b.topics.at(topic)->md5sum != ours)
    throw InputError(fmt::format("{}: topic {} is storm_sil/Truth of another definition (MD5 {}, this storm reads {})",
                                 b.name(), topic, b.topics.at(topic)->md5sum, ours));
  rosbag::View view;
  for (const auto& bag : b.bags) view.addQuery(*bag, rosbag::TopicQuery(topic));
  for (const rosbag::MessageInstance& m : view) {
    const auto bytes = raw_bytes(m);
    try {
      out.push_back(decode_truth(bytes.data(), bytes.size()));
    } catch (const WireError& e) {
      throw InputError(fmt::format("{}: topic {}, message at {:.6f} s: {}", b.file_of(m.getTime().toSec()), topic,
                                   m.getTime().toSec(), e.what()));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.stamp < y.stamp; });
  return out;
}

class BagSource final : public harness::FrameSource {
 public:
  BagSource(Bags bags, std::string topic, std::optional<PoseSeries> poses, std::string pose_source,
            std::vector<TruthMessage> truth, bool has_truth)
      : b_(std::move(bags)), topic_(std::move(topic)), poses_(std::move(poses)), pose_source_(std::move(pose_source)),
        truth_(std::move(truth)), has_truth_(has_truth) {
    for (const auto& bag : b_.bags) view_.addQuery(*bag, rosbag::TopicQuery(topic_));
    frames_ = view_.size();
    const auto* c = b_.topics.at(topic_);
    if (c->datatype == kLivoxCustomType) custom_.emplace(MsgDefinitions::parse(c->datatype, c->msg_def));
    it_ = view_.begin();
  }
  [[nodiscard]] uint64_t frames() const override { return frames_; }
  [[nodiscard]] bool has_truth() const override { return has_truth_; }
  harness::SourceFrame get(uint64_t k) override;
  /// Keeps the scans within the poses' span (pose_coverage); returns the warning line, "" if none.
  std::string skip_uncovered();
  /// The next cloud; `bag_time` gets its message's time (for where()).
  [[nodiscard]] Cloud decode_next(double& bag_time);
  /// "FILE: topic T, message at S s", for errors only.
  [[nodiscard]] std::string where(double bag_time) const {
    return fmt::format("{}: topic {}, message at {:.6f} s", b_.file_of(bag_time), topic_, bag_time);
  }
  /// How the first scan's points are timed (the convention found), for the summary.
  [[nodiscard]] std::string first_scan() const;

 private:
  Bags b_;
  std::string topic_;
  std::optional<PoseSeries> poses_;
  std::string pose_source_;
  std::vector<TruthMessage> truth_;
  bool has_truth_;
  rosbag::View view_;
  rosbag::View::iterator it_;
  uint64_t frames_ = 0;
  std::vector<bool> keep_;  // per message of the topic (empty: all); message_: the next one's index
  size_t message_ = 0;
  std::optional<MsgDefinitions> custom_;
  double last_stamp_ = -1e300;
};

Cloud BagSource::decode_next(double& bag_time) {
  for (; !keep_.empty() && it_ != view_.end() && !keep_[message_]; ++message_) ++it_;
  if (it_ == view_.end()) throw InputError(fmt::format("{}: topic {} ended early", b_.name(), topic_));
  const rosbag::MessageInstance& m = *it_;
  bag_time = m.getTime().toSec();
  const auto bytes = raw_bytes(m);
  ++it_;
  ++message_;
  try {
    return custom_ ? decode_livox_custom(*custom_, bytes.data(), bytes.size())
                   : decode_pointcloud2(bytes.data(), bytes.size());
  } catch (const WireError& e) {
    throw InputError(fmt::format("{}: {}", where(bag_time), e.what()));
  }
}

std::string BagSource::skip_uncovered() {
  if (!poses_ || poses_->size() == 0) return "";  // at rest, or one chain of static transforms: all covered
  std::vector<std::pair<double, double>> spans;
  for (it_ = view_.begin(), message_ = 0; it_ != view_.end();) {
    double bag_time = 0, a = 0, b = 0;
    frame_times(decode_next(bag_time), a, b);
    spans.emplace_back(a, b);
  }
  Coverage c = pose_coverage(spans, *poses_, b_.name(), topic_, pose_source_);
  keep_ = std::move(c.keep);
  frames_ = c.kept;
  it_ = view_.begin(), message_ = 0;
  return c.warning;
}

std::string BagSource::first_scan() const {
  rosbag::View first;
  for (const auto& bag : b_.bags) first.addQuery(*bag, rosbag::TopicQuery(topic_));
  const auto it = first.begin();
  const rosbag::MessageInstance& m = *it;
  const auto bytes = raw_bytes(m);
  try {
    const Cloud c = custom_ ? decode_livox_custom(*custom_, bytes.data(), bytes.size())
                            : decode_pointcloud2(bytes.data(), bytes.size());
    return fmt::format("{} ({} points in the first scan, frame '{}')", describe_time(c), c.points.size(), c.frame_id);
  } catch (const WireError& e) {
    throw InputError(fmt::format("{}: topic {}, message at {:.6f} s: {}", b_.file_of(m.getTime().toSec()), topic_,
                                 m.getTime().toSec(), e.what()));
  }
}

harness::SourceFrame BagSource::get(uint64_t k) {
  const auto t0 = std::chrono::steady_clock::now();
  double bag_time = 0;
  Cloud cloud;
  try {
    cloud = decode_next(bag_time);
  } catch (const rosbag::BagException& e) {
    throw InputError(fmt::format("{}: topic {}, scan {}: the bag does not read on ({})", b_.name(), topic_, k, e.what()));
  }
  harness::SourceFrame f;
  f.index = k;
  double t_start = 0, stamp = 0;
  frame_times(cloud, t_start, stamp);
  if (!(stamp > last_stamp_))
    throw InputError(fmt::format("{}: stamps going back: the scan of {:.6f} s follows one of {:.6f} s", where(bag_time), stamp,
                                 last_stamp_));
  last_stamp_ = stamp;
  const TruthMessage* truth = nullptr;
  if (has_truth_) {
    // The truth of this scan: the message stamped within half a scan period of the last point.
    const auto it = std::lower_bound(truth_.begin(), truth_.end(), stamp - 0.05,
                                     [](const TruthMessage& t, double s) { return t.stamp < s; });
    if (it == truth_.end() || it->stamp > stamp + 0.05)
      throw InputError(fmt::format("{}: no ground truth (storm_sil/Truth) within 50 ms of the scan at {:.6f} s", where(bag_time), stamp));
    truth = &*it;
    // A simulated scan's start and end, exact: the header stamp is rounded to the ns, and the last
    // point may be earlier than the last firing (its ray returned nothing).
    t_start = truth->scan_start;
    stamp = truth->scan_end;
  }
  if (poses_ && !poses_->covers(t_start, stamp))
    throw InputError(fmt::format("{}: the scan spans [{:.6f}, {:.6f}] s, but {} covers only [{:.6f}, {:.6f}] s "
                                 "(the poses must cover every scan; --static for a sensor at rest)",
                                 where(bag_time), t_start, stamp, pose_source_, poses_->first(), poses_->last()));
  const ScanTimes times{t_start, stamp};
  f.frame = make_frame(cloud, poses_ ? &*poses_ : nullptr, &times);
  if (truth) {
    f.truth = truth->objects;
    f.sensor_truth = truth->sensor;
  }
  f.sim_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

}  // namespace

std::unique_ptr<harness::FrameSource> bag_source(const std::vector<fs::path>& files, const BagOptions& o,
                                                 harness::SourceInfo& info, std::string& summary) {
  Bags b;
  open_bags(b, files);
  const std::string topic = pick_topic(b, o.topic, "cloud", "point-cloud (sensor_msgs/PointCloud2 or "
                                       "livox_ros_driver2/CustomMsg)", "--topic", true);
  std::optional<PoseSeries> poses;
  std::string pose_source = "none: a sensor at rest at the origin (--static)";
  try {
    if (!o.is_static && !o.world_frame.empty()) {
      poses = read_tf(b, o.world_frame, o.sensor_frame);
      pose_source = fmt::format("/tf {} -> {}", o.world_frame, o.sensor_frame);
    } else if (!o.is_static) {
      const std::string odom = pick_topic(b, o.odom_topic, "nav_msgs/Odometry", "odometry (nav_msgs/Odometry)",
                                          "--odom-topic", false);
      if (odom.empty())
        throw InputError(fmt::format("{}: no poses: the bag has no nav_msgs/Odometry topic. Give --frames WORLD,SENSOR "
                                     "(poses from /tf) or --static (a sensor at rest). The bag has:{}",
                                     b.name(), b.listing()));
      poses = read_odometry(b, odom);
      pose_source = "odometry " + odom;
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(fmt::format("{}: the bag does not read ({})", b.name(), e.what()));
  }
  const auto truth_topics = b.of_type(kTruthType);
  if (truth_topics.size() > 1) throw InputError(fmt::format("{}: {} storm_sil/Truth topics", b.name(), truth_topics.size()));
  const std::string truth_topic = truth_topics.empty() ? "" : truth_topics.front();
  auto truth = read_truth(b, truth_topic);
  const bool has_truth = !truth_topic.empty();
  info = {files.size() == 1 ? files.front().stem().string() : files.front().parent_path().filename().string(),
          b.name(), std::nullopt, 0.0, 2.0, -1, "", "unknown", "recorded"};
  double begin = 1e300, end = -1e300;
  {
    rosbag::View clouds;
    for (const auto& bag : b.bags) clouds.addQuery(*bag, rosbag::TopicQuery(topic));
    if (clouds.size() == 0) throw InputError(fmt::format("{}: topic {} has no messages", b.name(), topic));
    begin = clouds.getBeginTime().toSec();
    end = clouds.getEndTime().toSec();
    const double n = static_cast<double>(clouds.size());
    info.duration = end - begin + (n > 1 ? (end - begin) / (n - 1) : 0.1);
    info.burn_in = std::min(2.0, info.duration / 2);  // the scenarios' 2 s, or half of a shorter bag
  }
  if (poses) check_pose_gaps(*poses, o.max_pose_gap, b.name(), pose_source);
  auto src = std::make_unique<BagSource>(std::move(b), topic, std::move(poses), pose_source, std::move(truth), has_truth);
  const double all = static_cast<double>(src->frames());
  info.skipped = src->skip_uncovered();
  info.duration *= static_cast<double>(src->frames()) / all;  // the scans kept
  info.burn_in = std::min(2.0, info.duration / 2);
  summary = fmt::format("{}: {} scans on {} ({}), poses: {}, ground truth: {}", info.file, src->frames(), topic,
                        files.size() == 1 ? "one bag" : fmt::format("{} bags", files.size()), pose_source,
                        has_truth ? truth_topic : "none");
  try {
    summary += "; " + src->first_scan();
  } catch (const rosbag::BagException& e) {
    throw InputError(fmt::format("{}: topic {}: the first scan does not read ({})", info.file, topic, e.what()));
  }
  return src;
}

}  // namespace storm::rosio
