#include "cli/recording.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "cli/options.hpp"
#include "ros/bag_files.hpp"
#include "ros/message_store.hpp"
#include "ros/recording_source.hpp"
#include "ros/sim_mcap.hpp"
#include "storm_version.hpp"
#ifdef STORM_HAVE_ROS
#include "ros/bag_source.hpp"
#include "ros/bag_writer.hpp"
#endif

namespace storm::cli {

namespace fs = std::filesystem;
using namespace harness;

namespace {


#ifndef STORM_HAVE_ROS
[[noreturn]] void no_ros(const fs::path& what) {
  throw InputError(fmt::format("{}: this storm was built without ROS 1, so it reads and writes no bags "
                               "(bash scripts/setup.sh installs Debian's ROS 1 packages; then rebuild)",
                               what.string()));
}
#endif

}  // namespace

bool have_ros() {
#ifdef STORM_HAVE_ROS
  return true;
#else
  return false;
#endif
}

void add_bag_flags(cxxopts::OptionAdder& add) {
  add("topic", "bags: the point-cloud topic (default: the bag's one sensor_msgs/PointCloud2 or "
      "livox_ros_driver2/CustomMsg topic)", cxxopts::value<std::string>());
  add("odom-topic", "bags: the sensor's poses from this nav_msgs/Odometry topic (default: the bag's one)",
      cxxopts::value<std::string>());
  add("frames", "bags: WORLD,SENSOR: the sensor's poses from /tf and /tf_static instead of odometry",
      cxxopts::value<std::string>());
  add("static", "bags: the sensor is at rest (at the world origin): read no poses");
  add("max-pose-gap", "bags: s; a longer gap between two poses inside their span is an error (scans outside "
      "the span are skipped, with a warning) (default 0.5)", cxxopts::value<double>());
}

// A recording's ragged ends: the one warning line, also with --quiet.
static std::unique_ptr<FrameSource> warn_skipped(std::unique_ptr<FrameSource> src, const SourceInfo& info) {
  if (!info.skipped.empty()) fmt::print(stderr, "{}\n", info.skipped);
  return src;
}

static rosio::BagOptions bag_options(const cxxopts::ParseResult& r) {
  rosio::BagOptions o;
  if (r.count("topic")) o.topic = r["topic"].as<std::string>();
  if (r.count("odom-topic")) o.odom_topic = r["odom-topic"].as<std::string>();
  o.is_static = r.count("static") > 0;
  if (r.count("frames")) {
    const std::string f = r["frames"].as<std::string>();
    const size_t comma = f.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == f.size() || f.find(',', comma + 1) != std::string::npos)
      throw UsageError(fmt::format("--frames '{}': allowed WORLD,SENSOR (two frame names)", f));
    o.world_frame = f.substr(0, comma);
    o.sensor_frame = f.substr(comma + 1);
  }
  if ((r.count("frames") > 0) + o.is_static + (r.count("odom-topic") > 0) > 1)
    throw UsageError("give one of --odom-topic, --frames and --static");
  if (r.count("max-pose-gap")) o.max_pose_gap = r["max-pose-gap"].as<double>();
  if (!(o.max_pose_gap > 0) || o.max_pose_gap > 3600)
    throw UsageError(fmt::format("--max-pose-gap {}: allowed 0 < s <= 3600", o.max_pose_gap));
  return o;
}

std::unique_ptr<FrameSource> open_recording(const std::vector<std::string>& paths, const cxxopts::ParseResult& r,
                                            SourceInfo& info, bool quiet) {
  const auto all = [&](bool (*test)(const fs::path&)) {
    return std::all_of(paths.begin(), paths.end(), [&](const std::string& p) { return test(p); });
  };
  const bool bags = all(rosio::names_bags), ros2 = all(rosio::names_rosbag2);
  const bool bag_flags = r.count("topic") || r.count("odom-topic") || r.count("frames") || r.count("static") ||
                         r.count("max-pose-gap");
  if (!bags && !ros2) {
    if (paths.size() != 1) throw UsageError("name one recording folder, or bags (ROS 1 .bag; ROS 2 .mcap, .db3, rosbag2 folders)");
    if (bag_flags) throw UsageError("--topic, --odom-topic, --frames, --static and --max-pose-gap are for bags");
    return warn_skipped(recorded_source(paths.front(), info), info);
  }
  const rosio::BagOptions o = bag_options(r);
  std::string summary;
  std::unique_ptr<FrameSource> src;
  if (ros2) {
    std::vector<fs::path> files(paths.begin(), paths.end());
    fs::path at = fs::absolute(files.front()).lexically_normal();
    if (at.filename().empty()) at = at.parent_path();  // "folder/"
    const bool one_file = files.size() == 1 && !fs::is_directory(at);
    const std::string label = one_file ? at.stem().string() : fs::is_directory(at) ? at.filename().string()
                                                                                   : at.parent_path().filename().string();
    src = rosio::recording_source(rosio::open_rosbag2(files), label, o, info, summary);
  } else {
#ifdef STORM_HAVE_ROS
    std::vector<fs::path> files;
    for (const auto& p : paths)
      for (const auto& f : rosio::bag_files(p)) files.push_back(f);
    src = rosio::bag_source(files, o, info, summary);
#else
    no_ros(paths.front());
#endif
  }
  if (!quiet) fmt::print("{}\n", summary);
  return warn_skipped(std::move(src), info);
}

std::shared_ptr<RecordedDetections> read_recorded_detections(const std::string& spec) {
  if (spec.find(".bag") == std::string::npos || fs::path(spec).extension() == ".csv") return read_detections_csv(spec);
#ifdef STORM_HAVE_ROS
  return rosio::read_detections_bag(spec);
#else
  no_ros(spec);
#endif
}

static std::string library() { return fmt::format("storm-sil {}", STORM_VERSION); }

void write_run_bag(const std::string& dir, const RunResult& result) {
  rosio::write_detections_mcap(fs::path(dir) / "detections.mcap", result, library());
#ifdef STORM_HAVE_ROS
  rosio::write_detections_bag(fs::path(dir) / "detections.bag", result);
#else
  (void)dir;
  (void)result;
#endif
}

std::unique_ptr<ScanSink> mcap_sink(const std::string& dir, const std::string& name, bool livox_custom) {
  return std::make_unique<rosio::SimMcapWriter>(fs::path(dir) / (name + ".mcap"), rosio::SimBagOptions{livox_custom},
                                                library());
}

std::unique_ptr<ScanSink> bag_sink(const std::string& dir, const std::string& name, bool livox_custom) {
#ifdef STORM_HAVE_ROS
  return std::make_unique<rosio::SimBagWriter>(fs::path(dir) / (name + ".bag"), rosio::SimBagOptions{livox_custom});
#else
  (void)livox_custom;
  no_ros(fs::path(dir) / (name + ".bag"));
#endif
}

}  // namespace storm::cli
