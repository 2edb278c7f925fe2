#pragma once
// Which paths name ROS 1 bags (storm::rosmsg: no ROS needed, so that a build without ROS still
// tells a bag from a recording folder and says it cannot read it).
#include <filesystem>
#include <vector>

namespace storm::rosio {

/// Whether `path` names bags: a *.bag path (existing or not), or a folder holding *.bag files (and
/// no velodyne/).
bool names_bags(const std::filesystem::path& path);
/// The bags `path` names, in name order. Throws harness::InputError when there are none.
std::vector<std::filesystem::path> bag_files(const std::filesystem::path& path);

}  // namespace storm::rosio
