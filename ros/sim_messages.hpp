#pragma once
// What a simulated scan publishes, whatever the recording (ROS 1 bag, ROS 2 MCAP): its points in
// livox_ros_driver2's terms, the odometry samples over it, and its ground truth message.
#include <string>
#include <vector>

#include "ros/clouds.hpp"
#include "ros/pose_msgs.hpp"
#include "ros/storm_msgs.hpp"
#include "sim/scan.hpp"

namespace storm::rosio {

/// The scan's returns, times in ns since its first firing.
std::vector<LivoxPoint> livox_points(const sim::Scan& scan);
/// Odometry (the estimate where the scenario has one) at every 10th pose sample of the scan and
/// at its last: frame `world`, child `sensor`, twist the body velocity and rate.
std::vector<OdometryMessage> odometry_samples(const sim::Scan& scan, const std::string& world, const std::string& sensor);
/// The scan's exact start and end, the true sensor pose and every moving object.
TruthMessage truth_message(const sim::Scan& scan, const std::string& world);

}  // namespace storm::rosio
