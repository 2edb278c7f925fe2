#pragma once
// Recordings for storm replay and storm score: a folder in storm replay's layouts
// (SemanticKITTI-style or PCD), or ROS 1 bags (a .bag file, several, or a folder of them) where
// this storm was built with ROS; recorded detections as CSV or from a bag; a run's detections
// written as a bag beside results.json.
#include <memory>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "ros/sim_messages.hpp"

#include "harness/external.hpp"
#include "harness/result.hpp"
#include "harness/source.hpp"
#include "sim/camera.hpp"
#include "sim/scan.hpp"

namespace storm::cli {

/// --topic, --odom-topic, --frames WORLD,SENSOR, --static: how a bag's scans and poses are read.
void add_bag_flags(cxxopts::OptionAdder& add);

/// The frames of `paths` (one recording folder, or bags); prints what a bag gave (topics, poses,
/// the per-point time convention) unless `quiet`. Throws InputError / UsageError.
std::unique_ptr<harness::FrameSource> open_recording(const std::vector<std::string>& paths,
                                                     const cxxopts::ParseResult& r, harness::SourceInfo& info,
                                                     bool quiet);

/// FILE.csv, or FILE.bag[:TOPIC] (storm_sil/Detections).
std::shared_ptr<harness::RecordedDetections> read_recorded_detections(const std::string& spec);

/// Whether this storm reads and writes ROS 1 bags.
bool have_ros();

/// DIR/detections.mcap (every detector's detections and markers, ROS 2), and DIR/detections.bag (the
/// same, ROS 1) where this storm has ROS.
void write_run_bag(const std::string& dir, const harness::RunResult& result);

/// Where storm simulate --format rosbag or mcap puts its scans: DIR/NAME.bag (ros/bag_writer.hpp)
/// or DIR/NAME.mcap (ros/sim_mcap.hpp).
using ScanSink = rosio::SimRecorder;
std::unique_ptr<ScanSink> bag_sink(const std::string& dir, const std::string& name, bool livox_custom);
/// OUT/NAME.mcap (ROS 2; needs no ROS).
std::unique_ptr<ScanSink> mcap_sink(const std::string& dir, const std::string& name, bool livox_custom);

}  // namespace storm::cli
