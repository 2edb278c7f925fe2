#pragma once
// Tiny analytic scenes and exact answers for the simulator's tests.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/simulator.hpp"

namespace storm::test {

/// Distance from o along unit d to the inside of the box room [-X/2, X/2] x [-Y/2, Y/2] x [0, Z].
double ray_to_room(const sim::Vec3& o, const sim::Vec3& d, const sim::Vec3& room);
/// Signed distance from p to the surface of an axis-aligned box (negative inside).
double box_signed_distance(const sim::Vec3& p, const sim::Vec3& center, const sim::Vec3& size);
/// Point of a scan in the world frame, using the scan's per-point sensor pose.
sim::Vec3 world_point(const sim::Scan& scan, const sim::Point& p);
/// A fresh empty folder under the system temp folder (storm-test-NAME-PID), removed when the
/// test run ends (tests/main.cpp).
std::filesystem::path temp_dir(const std::string& name);
/// Removes every folder temp_dir made that still exists, unless `keep`; returns those left.
std::vector<std::filesystem::path> finish_temp_dirs(bool keep);
/// Runs the storm binary with `args` through the shell: exit code and stdout + stderr.
std::pair<int, std::string> shell(const std::string& args);
/// Starts the storm binary with `args`, SIGKILLs it after `seconds`; true when it was still running.
bool kill_after(const std::string& args, double seconds);
/// Every regular file under `dir`: relative path -> bytes.
std::map<std::string, std::string> tree(const std::filesystem::path& dir);
/// Writes `text` to `path`.
void write_text(const std::filesystem::path& path, const std::string& text);
/// Whole file as bytes.
std::string read_file(const std::filesystem::path& path);

/// A closed room of the given size (the analytic room, or its triangle mesh); the sensor static at
/// `sensor` with roll-pitch-yaw `rpy` (rad).
struct RoomScene {
  sim::Vec3 room;
  sim::World world;
  sim::SensorRig rig;
};
RoomScene make_room_scene(const sim::Vec3& room, const sim::Vec3& sensor,
                          const sim::Vec3& rpy = sim::Vec3::Zero(), bool mesh = false);
sim::SimulatorConfig noiseless();

}  // namespace storm::test
