// storm replay: detectors on a recorded sequence (SemanticKITTI-style, PCD, ROS 1 bags or ROS 2
// recordings), scored when it has truth.
#include <optional>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/job.hpp"
#include "cli/options.hpp"
#include "cli/recording.hpp"

namespace storm::cli {

using namespace harness;

// storm replay's options and help.
static VerbOptions replay_verb_options() {
  VerbOptions opts(
      "storm replay",
      "Run detectors on a recorded sequence, real or simulated: a SemanticKITTI-style folder\n"
      "(velodyne/*.bin, poses.txt, times.txt, optional odometry.csv for the body velocity) or a\n"
      "folder of PCD files with odometry.csv or poses.csv (columns stamp,x,y,z,qw,qx,qy,qz[,vx_body,\n"
      "vy_body,vz_body]). With a truth.csv (sim/README.md) it scores; otherwise --out gets the tracks\n"
      "per frame.\n"
      "Or ROS 1 bags (a .bag file, several, or a folder of them, one sequence in time order), or\n"
      "ROS 2 recordings (rosbag2 folders, .mcap or .db3 files, several in time order; CDR messages):\n"
      "the one sensor_msgs/PointCloud2 or livox_ros_driver2/CustomMsg topic (--topic), any per-point\n"
      "time field (livox timestamp/offset_time, Ouster t, Velodyne time), poses from the one\n"
      "nav_msgs/Odometry topic (--odom-topic), from /tf (--frames WORLD,SENSOR) or none (--static);\n"
      "with a storm_sil/Truth topic (storm simulate --format rosbag or mcap) it scores (ros/README.md).\n\n"
      "examples:\n  storm simulate scenarios/ci/human_04_short.yaml --out out/rec\n"
      "  storm replay out/rec --detector storm-ng\n"
      "  storm simulate scenarios/paper/humans_16.yaml --format rosbag --out out/h16\n"
      "  storm replay out/h16/humans_16.bag --detector all\n"
      "  storm replay robot.bag --topic /livox/lidar --frames odom,livox_frame --out out/robot\n"
      "  storm replay rosbag2_2026_12_24-10_00_00/ --odom-topic /Odometry\n");
  auto add = opts.add();
  add_job_flags(add, "storm-ng");
  add_bag_flags(add);
  add("dir", "recording folder or bags", cxxopts::value<std::vector<std::string>>());
  opts.positional("dir", "DIR | BAG...");
  return opts;
}

int cmd_replay(int argc, char** argv) {
  VerbOptions opts = replay_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (!r.count("dir")) throw UsageError("name one recording folder, or bags (.bag; ROS 2: .mcap, .db3, a rosbag2 folder)");
  SourceInfo info;
  auto src = open_recording(r["dir"].as<std::vector<std::string>>(), r, info, r.count("quiet") > 0);
  return run_and_report(*src, info, r, "replay");
}

}  // namespace storm::cli
