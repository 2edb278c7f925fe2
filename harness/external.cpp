#include "harness/external.hpp"


#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include <fmt/format.h>

#include "harness/exec_channel.hpp"
#include "harness/source.hpp"

namespace storm::harness {

namespace fs = std::filesystem;
using detector::Frame;
using detector::Track;

bool is_exec_name(const std::string& name) { return name.rfind("exec:", 0) == 0; }

ExecSpec parse_exec(const std::string& name, const fs::path& base) {
  if (!is_exec_name(name)) throw InputError(fmt::format("'{}' is not an exec:PATH[:ARGS] detector", name));
  const std::string rest = name.substr(5);
  const size_t colon = rest.find(':');
  ExecSpec s;
  s.program = rest.substr(0, colon);
  if (s.program.empty()) throw InputError(fmt::format("--detector {}: no program after 'exec:'", name));
  if (colon != std::string::npos) {
    std::istringstream args(rest.substr(colon + 1));
    for (std::string a; args >> a;) s.args.push_back(a);
  }
  if (s.program.find('/') != std::string::npos) {
    fs::path p = s.program;
    if (p.is_relative() && !base.empty()) p = base / p;
    if (!fs::is_regular_file(p) || access(p.c_str(), X_OK) != 0)
      throw InputError(fmt::format("--detector {}: '{}' is not an executable file", name, p.string()));
    s.program = p.string();
  }  // a bare name is looked up in PATH when it starts
  return s;
}

namespace {

using Clock = ExecChannel::Clock;

// Little-endian encoding (the protocol's byte order; this harness runs on little-endian hosts).
template <typename T>
void put(std::string& b, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  b.append(raw, sizeof(T));
}
template <typename T>
T get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

void put_pose(std::string& b, const detector::Pose& T) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) put<double>(b, T.matrix()(r, c));
}

std::string pose_text(const detector::Pose& T) {
  std::string s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) s += fmt::format("{}{}", r || c ? " " : "", T.matrix()(r, c));
  return s;
}

class ExecDetector final : public detector::Detector {
 public:
  ExecDetector(std::string name, ExecSpec spec)
      : name_(std::move(name)), spec_(spec), io_(name_, std::move(spec), [this] { return where(); }) {
    io_.start();
    const std::string hello = io_.read_line(Clock::now() + seconds(spec_.start_timeout), "its hello line");
    std::istringstream h(hello);
    std::string magic, mode;
    uint32_t version = 0;
    h >> magic >> version >> mode;
    if (magic != "STORM-SIL-DETECTOR" || !h || (mode != "binary" && mode != "text"))
      fail(fmt::format("expected the hello line 'STORM-SIL-DETECTOR {} binary' (or text), got '{}'",
                             kExecProtocolVersion, excerpt(hello)));
    if (version != kExecProtocolVersion)
      fail(fmt::format("it speaks protocol version {}; this harness speaks version {}", version,
                             kExecProtocolVersion));
    binary_ = mode == "binary";
    hello_done_ = true;
    io_.mark_started();
  }

  std::vector<Track> process(const Frame& frame) override {
    stamp_ = frame.stamp;
    const auto deadline = Clock::now() + seconds(spec_.frame_timeout);
    io_.write_all(binary_ ? encode_binary(frame) : encode_text(frame), deadline);
    auto tracks = binary_ ? read_binary(deadline) : read_text(deadline);
    ++index_;
    return tracks;
  }
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] const detector::StageTimes& last_times() const override { return times_; }
  [[nodiscard]] const detector::InputWarnings& warnings() const override { return warnings_; }

 private:
  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  [[nodiscard]] std::string where() const {
    return hello_done_ ? fmt::format("{}: frame {} (stamp {:.6f} s)", name_, index_, stamp_) : name_ + ": at start";
  }
  [[noreturn]] void fail(const std::string& what) { io_.fail(what); }

  std::string encode_binary(const Frame& f) const {
    std::string b;
    b.reserve(176 + f.sensor_poses.poses.size() * 96 + f.points.size() * 20);
    b.append("SFRM", 4);
    put<uint32_t>(b, kExecProtocolVersion);
    put<uint64_t>(b, index_);
    put<double>(b, f.t_start);
    put<double>(b, f.stamp);
    put_pose(b, f.T_world_sensor);
    for (int i = 0; i < 3; ++i) put<double>(b, f.v_body[i]);
    put<double>(b, f.sensor_poses.t0);
    put<double>(b, f.sensor_poses.dt);
    put<uint32_t>(b, static_cast<uint32_t>(f.sensor_poses.poses.size()));
    put<uint32_t>(b, static_cast<uint32_t>(f.points.size()));
    for (const auto& T : f.sensor_poses.poses) put_pose(b, T);
    for (const auto& p : f.points) {
      put<float>(b, p.x), put<float>(b, p.y), put<float>(b, p.z);
      put<float>(b, p.intensity), put<float>(b, p.t);
    }
    return b;
  }

  std::string encode_text(const Frame& f) const {
    std::string b = fmt::format("frame {} {} {} {} {}\n", index_, f.t_start, f.stamp, f.points.size(),
                                f.sensor_poses.poses.size());
    b += "pose " + pose_text(f.T_world_sensor) + "\n";
    b += fmt::format("velocity {} {} {}\n", f.v_body.x(), f.v_body.y(), f.v_body.z());
    b += fmt::format("poses {} {}\n", f.sensor_poses.t0, f.sensor_poses.dt);
    for (const auto& T : f.sensor_poses.poses) b += pose_text(T) + "\n";
    for (const auto& p : f.points) b += fmt::format("{} {} {} {} {}\n", p.x, p.y, p.z, p.intensity, p.t);
    return b;
  }

  void check_frame(uint64_t index, double stamp, double tolerance) {
    if (index != index_)
      fail(fmt::format("it answered for frame {}, expected frame {}", index, index_));
    if (!(std::abs(stamp - stamp_) <= tolerance))
      fail(fmt::format("it answered with stamp {:.9f} s, expected {:.9f} s (the frame's stamp)", stamp, stamp_));
  }

  void check_track(const Track& t, size_t i) {
    const bool ok = t.position.allFinite() && t.velocity.allFinite() && t.box_min.allFinite() &&
                    t.box_max.allFinite();
    if (!ok) fail(fmt::format("detection {} of its answer has a non-finite value", i));
  }

  std::vector<Track> read_binary(Clock::time_point deadline) {
    const std::string what = fmt::format("the answer SDET {} for frame {}", kExecProtocolVersion, index_);
    const char* h = io_.read_bytes(32, deadline, what);
    if (std::memcmp(h, "SDET", 4) != 0)
      fail(fmt::format("expected {} (starting with the bytes 'SDET'), got '{}'", what,
                       excerpt(std::string_view(h, 32), 32)));
    const auto version = get<uint32_t>(h + 4);
    if (version != kExecProtocolVersion)
      fail(fmt::format("its answer has protocol version {}, expected {}", version, kExecProtocolVersion));
    const auto index = get<uint64_t>(h + 8);
    const auto stamp = get<double>(h + 16);
    const auto count = get<uint32_t>(h + 24);
    check_frame(index, stamp, 0.0);
    if (count > 100000) fail(fmt::format("its answer claims {} detections (at most 100000)", count));
    std::vector<Track> out(count);
    for (uint32_t i = 0; i < count; ++i) {
      const char* d = io_.read_bytes(104, deadline, fmt::format("detection {} of {}", i, count));
      Track& t = out[i];
      t.id = get<uint32_t>(d);
      const auto flags = get<uint32_t>(d + 4);
      for (int k = 0; k < 3; ++k) {
        t.position[k] = get<double>(d + 8 + 8 * k);
        t.velocity[k] = flags & 2u ? get<double>(d + 32 + 8 * k) : 0.0;
        t.box_min[k] = flags & 1u ? get<double>(d + 56 + 8 * k) : t.position[k];
        t.box_max[k] = flags & 1u ? get<double>(d + 80 + 8 * k) : t.position[k];
      }
      check_track(t, i);
    }
    return out;
  }

  std::vector<Track> read_text(Clock::time_point deadline) {
    const std::string what = fmt::format("the line 'detections {} {:.6f} COUNT'", index_, stamp_);
    const std::string head = io_.read_line(deadline, what);
    std::istringstream hs(head);
    std::string word;
    uint64_t index = 0;
    double stamp = 0;
    long long count = -1;
    hs >> word >> index >> stamp >> count;
    if (word != "detections" || !hs || count < 0 || count > 100000)
      fail(fmt::format("expected {}, got '{}'", what, excerpt(head)));
    check_frame(index, stamp, 1e-6);
    std::vector<Track> out(static_cast<size_t>(count));
    for (size_t i = 0; i < out.size(); ++i) {
      const std::string line = io_.read_line(deadline, fmt::format("detection line {} of {}", i + 1, count));
      std::istringstream ls(line);
      Track& t = out[i];
      long long id = -1;
      ls >> id >> t.position.x() >> t.position.y() >> t.position.z();
      if (!ls || id < 0 || id > 0xffffffffLL)
        fail(fmt::format("expected detection line {} of {} 'ID X Y Z [box MINX MINY MINZ MAXX MAXY MAXZ] "
                         "[velocity VX VY VZ]', got '{}'",
                         i + 1, count, excerpt(line)));
      t.id = static_cast<uint32_t>(id);
      t.box_min = t.box_max = t.position;
      for (std::string key; ls >> key;) {
        if (key == "box")
          ls >> t.box_min.x() >> t.box_min.y() >> t.box_min.z() >> t.box_max.x() >> t.box_max.y() >>
              t.box_max.z();
        else if (key == "velocity")
          ls >> t.velocity.x() >> t.velocity.y() >> t.velocity.z();
        else
          ls.setstate(std::ios::failbit);
        if (!ls)
          fail(fmt::format("detection line {} of {}: expected 'box' + 6 numbers or 'velocity' + 3 numbers "
                           "after X Y Z, got '{}'",
                           i + 1, count, excerpt(line)));
      }
      check_track(t, i);
    }
    return out;
  }

  std::string name_;
  ExecSpec spec_;
  ExecChannel io_;
  bool binary_ = true, hello_done_ = false;
  uint64_t index_ = 0;
  double stamp_ = 0;
  detector::StageTimes times_;
  detector::InputWarnings warnings_;
};

}  // namespace

std::unique_ptr<detector::Detector> make_exec_detector(const std::string& name, const ExecSpec& spec) {
  return std::make_unique<ExecDetector>(name, spec);
}

}  // namespace storm::harness
