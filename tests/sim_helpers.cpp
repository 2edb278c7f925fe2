#include "sim_helpers.hpp"

#include <unistd.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <vector>

#include <fmt/format.h>

namespace storm::test {

double ray_to_room(const sim::Vec3& o, const sim::Vec3& d, const sim::Vec3& room) {
  const sim::Vec3 lo(-room.x() / 2, -room.y() / 2, 0), hi(room.x() / 2, room.y() / 2, room.z());
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) t = std::min(t, (hi[i] - o[i]) / d[i]);
    if (d[i] < 0) t = std::min(t, (lo[i] - o[i]) / d[i]);
  }
  return t;
}

double box_signed_distance(const sim::Vec3& p, const sim::Vec3& center, const sim::Vec3& size) {
  const sim::Vec3 q = (p - center).cwiseAbs() - size / 2;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

sim::Vec3 world_point(const sim::Scan& scan, const sim::Point& p) {
  return scan.sensor_poses.at(scan.t_start + p.t) * sim::Vec3(p.x, p.y, p.z);
}

std::pair<int, std::string> shell(const std::string& args) {
  const std::string cmd = std::string(STORM_BINARY) + " " + args + " 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = std::fread(buf.data(), 1, buf.size(), f)) out.append(buf.data(), n);
  const int status = ::pclose(f);
  return {WEXITSTATUS(status), out};
}

bool kill_after(const std::string& args, double seconds) {
  const std::string cmd = fmt::format(
      "bash -c '( exec {} {} >/dev/null 2>&1 ) & p=$!; sleep {}; if kill -9 $p 2>/dev/null; then echo killed; fi; "
      "wait $p 2>/dev/null; true'",
      STORM_BINARY, args, seconds);
  FILE* f = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 256> buf{};
  while (size_t n = std::fread(buf.data(), 1, buf.size(), f)) out.append(buf.data(), n);
  ::pclose(f);
  return out.find("killed") != std::string::npos;
}

std::map<std::string, std::string> tree(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[std::filesystem::relative(e.path(), dir).string()] = read_file(e.path());
  return out;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

namespace {
struct TempDirs {
  std::mutex mutex;
  std::vector<std::filesystem::path> made;
};
TempDirs& temp_dirs() {
  static TempDirs dirs;
  return dirs;
}
}  // namespace

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("storm-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto& dirs = temp_dirs();
  const std::lock_guard<std::mutex> lock(dirs.mutex);
  if (std::find(dirs.made.begin(), dirs.made.end(), dir) == dirs.made.end()) dirs.made.push_back(dir);
  return dir;
}

std::vector<std::filesystem::path> finish_temp_dirs(bool keep) {
  auto& dirs = temp_dirs();
  const std::lock_guard<std::mutex> lock(dirs.mutex);
  std::vector<std::filesystem::path> left;
  for (const auto& d : dirs.made) {
    std::error_code ec;
    if (!std::filesystem::exists(d, ec)) continue;
    if (!keep) std::filesystem::remove_all(d, ec);
    if (keep || ec) left.push_back(d);
  }
  dirs.made.clear();
  return left;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RoomScene make_room_scene(const sim::Vec3& room, const sim::Vec3& sensor, const sim::Vec3& rpy, bool mesh) {
  RoomScene s{room, sim::World(), {}};
  if (mesh)
    s.world.add_static("room", sim::make_room(room));
  else
    s.world.set_room(room);
  s.rig.platform = std::make_shared<sim::StaticTrajectory>(sim::make_pose(sensor, rpy.x(), rpy.y(), rpy.z()));
  return s;
}

sim::SimulatorConfig noiseless() {
  sim::SimulatorConfig c;
  c.sensor.range_sigma = 0;
  c.sensor.angle_sigma_deg = 0;
  return c;
}

}  // namespace storm::test
