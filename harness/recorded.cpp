// Detections recorded offline (storm score --detections) and the CSV that runs write
// (detections/NAME.csv): read, matched to frames by stamp, written exactly.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <string_view>

#include <fmt/format.h>

#include "harness/external.hpp"
#include "harness/source.hpp"

namespace storm::harness {

using detector::Frame;
using detector::Track;

size_t RecordedDetections::unused_rows() const {
  size_t n = 0;
  for (size_t i = 0; i < frames.size(); ++i)
    if (!used[i]) n += frames[i].second.size();
  return n;
}

namespace {

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> out;
  for (size_t a = 0;;) {
    const size_t b = line.find(',', a);
    out.push_back(line.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
    if (b == std::string_view::npos) break;
    a = b + 1;
  }
  for (auto& f : out) {
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
  }
  return out;
}

}  // namespace

std::shared_ptr<RecordedDetections> read_detections_csv(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read: {}", file, std::strerror(errno)));
  auto rec = std::make_shared<RecordedDetections>();
  rec->file = file;
  std::string line;
  size_t lineno = 0;
  std::map<std::string, size_t> col;
  const char* required[] = {"stamp", "id", "x", "y", "z"};
  std::vector<std::pair<double, Track>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const auto f = split_csv(line);
    if (col.empty()) {
      for (size_t i = 0; i < f.size(); ++i)
        if (!col.emplace(std::string(f[i]), i).second)
          throw InputError(fmt::format("{}:{}: the header names column '{}' twice", file, lineno, f[i]));
      for (const char* c : required)
        if (!col.count(c))
          throw InputError(fmt::format("{}:{}: the header has no column '{}' (needed: stamp,id,x,y,z; optional: "
                                       "vx,vy,vz,min_x,min_y,min_z,max_x,max_y,max_z)",
                                       file, lineno, c));
      const bool any_box = col.count("min_x") || col.count("max_x");
      for (const char* c : {"min_x", "min_y", "min_z", "max_x", "max_y", "max_z"})
        if (any_box && !col.count(c))
          throw InputError(fmt::format("{}:{}: a box needs all of min_x,min_y,min_z,max_x,max_y,max_z; '{}' is missing",
                                       file, lineno, c));
      continue;
    }
    if (f.size() != col.size())
      throw InputError(fmt::format("{}:{}: {} fields, the header has {}", file, lineno, f.size(), col.size()));
    const auto number = [&](const char* name, bool need) -> std::optional<double> {
      const auto it = col.find(name);
      if (it == col.end()) return std::nullopt;
      const std::string_view v = f[it->second];
      if (v.empty() && !need) return std::nullopt;
      double x = 0;
      const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
      if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !std::isfinite(x))
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a finite number", file, lineno, name, v));
      return x;
    };
    const double stamp = *number("stamp", true);
    const double id = *number("id", true);
    if (!(id >= 0 && id <= 4294967295.0 && id == std::floor(id)))
      throw InputError(fmt::format("{}:{}: column 'id': {} is not an integer 0 .. 4294967295", file, lineno, id));
    Track t;
    t.id = static_cast<uint32_t>(id);
    t.position = {*number("x", true), *number("y", true), *number("z", true)};
    t.box_min = t.box_max = t.position;
    if (const auto vx = number("vx", false)) t.velocity = {*vx, number("vy", true).value_or(0), number("vz", true).value_or(0)};
    if (const auto mx = number("min_x", false)) {
      t.box_min = {*mx, *number("min_y", true), *number("min_z", true)};
      t.box_max = {*number("max_x", true), *number("max_y", true), *number("max_z", true)};
    }
    rows.emplace_back(stamp, t);
  }
  if (col.empty()) throw InputError(fmt::format("{}: empty (expected a header naming stamp,id,x,y,z)", file));
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [stamp, t] : rows) {
    if (rec->frames.empty() || rec->frames.back().first != stamp) rec->frames.push_back({stamp, {}});
    rec->frames.back().second.push_back(t);
  }
  rec->used.assign(rec->frames.size(), false);
  rec->rows = rows.size();
  return rec;
}

namespace {

class RecordedDetector final : public detector::Detector {
 public:
  RecordedDetector(std::string name, std::shared_ptr<RecordedDetections> rec, double tolerance)
      : name_(std::move(name)), rec_(std::move(rec)), tolerance_(tolerance) {}
  std::vector<Track> process(const Frame& frame) override {
    auto& fr = rec_->frames;
    auto it = std::lower_bound(fr.begin(), fr.end(), frame.stamp - tolerance_,
                               [](const auto& e, double s) { return e.first < s; });
    std::vector<Track> out;
    for (; it != fr.end() && it->first <= frame.stamp + tolerance_; ++it) {
      rec_->used[static_cast<size_t>(it - fr.begin())] = true;
      out.insert(out.end(), it->second.begin(), it->second.end());
    }
    return out;
  }
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] const detector::StageTimes& last_times() const override { return times_; }
  [[nodiscard]] const detector::InputWarnings& warnings() const override { return warnings_; }

 private:
  std::string name_;
  std::shared_ptr<RecordedDetections> rec_;
  double tolerance_;
  detector::StageTimes times_;
  detector::InputWarnings warnings_;
};

}  // namespace

std::unique_ptr<detector::Detector> make_recorded_detector(const std::string& name,
                                                           std::shared_ptr<RecordedDetections> recorded,
                                                           double tolerance) {
  return std::make_unique<RecordedDetector>(name, std::move(recorded), tolerance);
}

std::string detections_csv(const std::vector<FrameDetections>& frames) {
  std::string out = "frame,stamp,id,x,y,z,vx,vy,vz,min_x,min_y,min_z,max_x,max_y,max_z\n";
  for (const auto& f : frames)
    for (const auto& t : f.tracks)
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", f.frame, f.stamp, t.id, t.position.x(),
                         t.position.y(), t.position.z(), t.velocity.x(), t.velocity.y(), t.velocity.z(),
                         t.box_min.x(), t.box_min.y(), t.box_min.z(), t.box_max.x(), t.box_max.y(),
                         t.box_max.z());
  return out;
}

}  // namespace storm::harness
