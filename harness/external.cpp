#include "harness/external.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "harness/source.hpp"

extern char** environ;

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

using Clock = std::chrono::steady_clock;

/// Printable excerpt of what a client wrote, for error messages.
std::string excerpt(std::string_view s, size_t max = 60) {
  std::string out;
  for (const char c : s.substr(0, max)) {
    if (c >= 32 && c < 127)
      out += c;
    else
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
  }
  if (s.size() > max) out += "...";
  return out;
}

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
  ExecDetector(std::string name, ExecSpec spec) : name_(std::move(name)), spec_(std::move(spec)) {
    ::signal(SIGPIPE, SIG_IGN);  // a client that died makes write() fail with EPIPE instead
    start();
    const std::string hello = read_line(Clock::now() + seconds(spec_.start_timeout), "its hello line");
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
  }

  ~ExecDetector() override { stop(); }

  std::vector<Track> process(const Frame& frame) override {
    stamp_ = frame.stamp;
    const auto deadline = Clock::now() + seconds(spec_.frame_timeout);
    write_all(binary_ ? encode_binary(frame) : encode_text(frame), deadline);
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

  void start() {
    int to_child[2], from_child[2];
    if (pipe2(to_child, O_CLOEXEC) != 0) throw ExternalError(fmt::format("{}: pipe: {}", name_, strerror(errno)));
    if (pipe2(from_child, O_CLOEXEC) != 0) {
      close(to_child[0]), close(to_child[1]);
      throw ExternalError(fmt::format("{}: pipe: {}", name_, strerror(errno)));
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, to_child[0], 0);
    posix_spawn_file_actions_adddup2(&fa, from_child[1], 1);
    std::vector<std::string> argv_s = {spec_.program};
    argv_s.insert(argv_s.end(), spec_.args.begin(), spec_.args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, spec_.program.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(to_child[0]);
    close(from_child[1]);
    in_ = to_child[1];
    out_ = from_child[0];
    if (rc != 0) {
      pid_ = -1;
      stop();
      throw ExternalError(fmt::format("{}: cannot start '{}': {}", name_, spec_.program, strerror(rc)));
    }
    fcntl(in_, F_SETFL, fcntl(in_, F_GETFL) | O_NONBLOCK);
    fcntl(out_, F_SETFL, fcntl(out_, F_GETFL) | O_NONBLOCK);
  }

  /// Closes the client's stdin, gives it a second to exit, then kills it.
  void stop(bool kill_now = false) {
    if (in_ >= 0) close(in_), in_ = -1;
    if (out_ >= 0) close(out_), out_ = -1;
    if (pid_ <= 0) return;
    const auto until = Clock::now() + std::chrono::seconds(1);
    while (!kill_now && Clock::now() < until) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return void(pid_ = -1);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

  /// How the client ended, after its pipe closed ("exited with status 3", "killed by signal 11 ...").
  std::string exit_status() {
    if (pid_ <= 0) return "is not running";
    int st = 0;
    pid_t got = 0;
    for (int i = 0; i < 200 && (got = waitpid(pid_, &st, WNOHANG)) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (got != pid_) return "closed its output";
    pid_ = -1;
    if (WIFEXITED(st)) return fmt::format("exited with status {}", WEXITSTATUS(st));
    if (WIFSIGNALED(st)) return fmt::format("was killed by signal {} ({})", WTERMSIG(st), strsignal(WTERMSIG(st)));
    return "ended";
  }

  [[noreturn]] void fail(const std::string& what) {
    stop(true);
    if (!hello_done_) throw ExternalError(fmt::format("{}: at start: {}", name_, what));
    throw ExternalError(fmt::format("{}: frame {} (stamp {:.6f} s): {}", name_, index_, stamp_, what));
  }
  [[noreturn]] void fail_ended(const std::string& expected) {
    const std::string how = exit_status();
    fail(fmt::format("the program {} while the harness waited for {}", how, expected));
  }

  void write_all(const std::string& data, Clock::time_point deadline) {
    size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = write(in_, data.data() + done, data.size() - done);
      if (n > 0) {
        done += static_cast<size_t>(n);
        continue;
      }
      if (n < 0 && errno == EPIPE) fail_ended("it to read the frame");
      if (n < 0 && errno != EAGAIN && errno != EINTR) fail(fmt::format("write: {}", strerror(errno)));
      wait_fd(in_, POLLOUT, deadline, "it to read the frame");
    }
  }

  void wait_fd(int fd, short events, Clock::time_point deadline, const std::string& expected) {
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0)
        fail(hello_done_ ? fmt::format("no answer within {} s (--exec-timeout) while the harness waited for {}",
                                       spec_.frame_timeout, expected)
                         : fmt::format("no hello line within {} s", spec_.start_timeout));
      pollfd p{fd, events, 0};
      const int r = poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
      if (r > 0) return;
      if (r < 0 && errno != EINTR) fail(fmt::format("poll: {}", strerror(errno)));
    }
  }

  /// Appends what the client wrote to buf_; false at end of file.
  bool fill(Clock::time_point deadline, const std::string& expected) {
    wait_fd(out_, POLLIN, deadline, expected);
    char chunk[65536];
    const ssize_t n = read(out_, chunk, sizeof chunk);
    if (n > 0) {
      buf_.append(chunk, static_cast<size_t>(n));
      return true;
    }
    if (n == 0) return false;
    if (errno == EAGAIN || errno == EINTR) return true;
    fail(fmt::format("read: {}", strerror(errno)));
  }

  std::string read_line(Clock::time_point deadline, const std::string& expected) {
    for (;;) {
      const size_t nl = buf_.find('\n', pos_);
      if (nl != std::string::npos) {
        std::string line = buf_.substr(pos_, nl - pos_);
        pos_ = nl + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
      }
      if (buf_.size() - pos_ > (1u << 20)) fail(fmt::format("a line over 1 MiB where it should write {}", expected));
      compact();
      if (!fill(deadline, expected)) {
        if (!hello_done_) {
          const std::string how = exit_status();
          fail(fmt::format("the program {} before writing its hello line{}", how,
                           buf_.size() > pos_ ? " (it wrote '" + excerpt(buf_.substr(pos_)) + "')" : ""));
        }
        fail_ended(expected);
      }
    }
  }

  const char* read_bytes(size_t n, Clock::time_point deadline, const std::string& expected) {
    while (buf_.size() - pos_ < n) {
      compact();
      if (!fill(deadline, expected)) fail_ended(expected);
    }
    const char* p = buf_.data() + pos_;
    pos_ += n;
    return p;
  }
  void compact() {
    if (pos_ > 0) buf_.erase(0, pos_), pos_ = 0;
  }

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
    const char* h = read_bytes(32, deadline, what);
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
      const char* d = read_bytes(104, deadline, fmt::format("detection {} of {}", i, count));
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
    const std::string head = read_line(deadline, what);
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
      const std::string line = read_line(deadline, fmt::format("detection line {} of {}", i + 1, count));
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
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  bool binary_ = true, hello_done_ = false;
  std::string buf_;
  size_t pos_ = 0;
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
