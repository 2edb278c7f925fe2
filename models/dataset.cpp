#include "models/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::models {

namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) throw DatasetError(fmt::format("{}: cannot read the file", f.string()));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> lines_of(const fs::path& f) {
  std::istringstream in(read_all(f));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

}  // namespace

std::string encode_target(const std::vector<uint8_t>& grid) { return {grid.begin(), grid.end()}; }

std::vector<fs::path> list_sequences(const fs::path& split_dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(split_dir)) return out;
  for (const auto& e : fs::directory_iterator(split_dir))
    if (e.is_directory() && fs::exists(e.path() / "poses.txt")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::array<float, 4>> read_points(const Sequence& s, size_t k) {
  const fs::path f = s.dir / "velodyne" / fmt::format("{:06d}.bin", k);
  const std::string bin = read_all(f);
  if (bin.size() % 16) throw DatasetError(fmt::format("{}: not whole float32 x4 points", f.string()));
  std::vector<std::array<float, 4>> pts(bin.size() / 16);
  std::memcpy(pts.data(), bin.data(), bin.size());
  for (auto& p : pts) p[3] *= 255.f;
  return pts;
}

std::vector<uint32_t> read_labels(const Sequence& s, size_t k) {
  const fs::path f = s.dir / "labels" / fmt::format("{:06d}.label", k);
  const std::string bin = read_all(f);
  if (bin.size() % 4) throw DatasetError(fmt::format("{}: not whole uint32 labels", f.string()));
  std::vector<uint32_t> labels(bin.size() / 4);
  std::memcpy(labels.data(), bin.data(), bin.size());
  return labels;
}

Sequence load_sequence(const fs::path& dir, const BevConfig& c, bool points) {
  Sequence s;
  s.name = dir.filename().string();
  s.dir = dir;
  const auto poses = lines_of(dir / "poses.txt");
  const auto odo = lines_of(dir / "odometry.csv");
  const size_t n = poses.size();
  if (odo.size() != n + 1)
    throw DatasetError(
        fmt::format("{}: {} rows for {} poses", (dir / "odometry.csv").string(), odo.empty() ? 0 : odo.size() - 1, n));
  const size_t cells = static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells);
  for (size_t k = 0; k < n; ++k) {
    ScanInput in;
    std::istringstream ps(poses[k]);
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i)
      if (!(ps >> M(i / 4, i % 4)))
        throw DatasetError(
            fmt::format("{}:{}: expected 12 numbers", (dir / "poses.txt").string(), k + 1));
    in.T_world_sensor.matrix() = M;
    std::vector<double> row;
    std::istringstream os(odo[k + 1]);
    for (std::string cell; std::getline(os, cell, ',');) row.push_back(std::atof(cell.c_str()));
    if (row.size() < 12)
      throw DatasetError(fmt::format("{}:{}: short row", (dir / "odometry.csv").string(), k + 2));
    in.v_body = {row[9], row[10], row[11]};
    const std::string stem = fmt::format("{:06d}", k);
    if (points) in.points = read_points(s, k);
    else if (!fs::is_regular_file(dir / "velodyne" / (stem + ".bin")))
      throw DatasetError(fmt::format("{}: cannot read the file", (dir / "velodyne" / (stem + ".bin")).string()));
    std::string t = read_all(dir / "bev" / (stem + ".bin"));
    if (t.size() != cells)
      throw DatasetError(fmt::format("{}: {} bytes, expected {} (cells^2): a dataset of another grid?",
                                           (dir / "bev" / (stem + ".bin")).string(), t.size(), cells));
    s.targets.emplace_back(t.begin(), t.end());
    s.scans.push_back(std::move(in));
  }
  return s;
}

void make_sample(const BevConfig& c, const std::vector<ScanInput>& scans, size_t k, int history,
                 std::vector<Pillars>& pillars, std::vector<Eigen::Vector3d>& velocities, bool aligned,
                 int stride, const Eigen::Vector2d& shift) {
  pillars.clear();
  velocities.clear();
  const Eigen::Vector2d center = grid_center(c, scans[k].T_world_sensor.translation()) + shift;
  for (int t = history - 1; t >= 0; --t) {
    const size_t j = history_scan(k, t, stride);
    pillars.push_back(
        pillarize(c, scans[j], aligned ? center : grid_center(c, scans[j].T_world_sensor.translation()) + shift));
    velocities.push_back(scans[j].v_body);
  }
}

}  // namespace storm::models
