// An external detector in C++ speaking the harness's exec protocol, binary mode (harness/README.md,
// "External detectors"). It wraps one of the built-in detectors so that the external path can be
// checked against the in-process one:
//
//   storm run scenarios/ci/box_crossing.yaml --detector storm-ng,exec:build/harness/storm-exec-client:storm-ng
//
// must give the two identical metrics. To put your own detector in the loop, copy this file and
// replace `detector->process(frame)` with your code: the framing below is all the protocol there is.
// Everything it needs from the project is detector::Frame / Track and make_detector.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "detector/detector.hpp"

namespace {

using storm::detector::Frame;
using storm::detector::Pose;
using storm::detector::Track;

constexpr uint32_t kVersion = 1;

/// Reads exactly n bytes from stdin; false at a clean end of input (the harness is done).
bool read_exact(void* dst, size_t n) {
  return std::fread(dst, 1, n, stdin) == n;
}

template <typename T>
T take(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

template <typename T>
void put(std::string& b, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  b.append(raw, sizeof(T));
}

Pose take_pose(const char*& p) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = take<double>(p);
  return T;
}

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "storm-exec-client: %s\n", why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) die("usage: storm-exec-client DETECTOR (storm, storm-ng, dynablox, lvdot-nc)");
  std::unique_ptr<storm::detector::Detector> detector;
  try {
    detector = storm::detector::make_detector(argv[1]);
  } catch (const std::exception& e) {
    die(e.what());
  }
  // Hello: protocol version and mode, one line, before anything else.
  std::setvbuf(stdin, nullptr, _IOFBF, 1 << 20);
  std::setvbuf(stdout, nullptr, _IOFBF, 1 << 16);
  std::printf("STORM-SIL-DETECTOR %u binary\n", kVersion);
  std::fflush(stdout);
  std::vector<char> buf;
  for (;;) {
    // Frame header: 176 bytes (layout in harness/README.md).
    char head[176];
    if (!read_exact(head, 4)) return 0;  // end of input: the run is over
    if (!read_exact(head + 4, sizeof head - 4)) die("input ended inside a frame header");
    const char* p = head;
    if (std::memcmp(p, "SFRM", 4) != 0) die("expected a frame (SFRM)");
    p += 4;
    if (take<uint32_t>(p) != kVersion) die("unknown protocol version");
    const auto index = take<uint64_t>(p);
    Frame f;
    f.t_start = take<double>(p);
    f.stamp = take<double>(p);
    f.T_world_sensor = take_pose(p);
    for (int i = 0; i < 3; ++i) f.v_body[i] = take<double>(p);
    f.sensor_poses.t0 = take<double>(p);
    f.sensor_poses.dt = take<double>(p);
    const auto n_poses = take<uint32_t>(p);
    const auto n_points = take<uint32_t>(p);
    buf.resize(size_t{n_poses} * 96 + size_t{n_points} * 20);
    if (!read_exact(buf.data(), buf.size())) die("input ended inside a frame");
    p = buf.data();
    for (uint32_t i = 0; i < n_poses; ++i) f.sensor_poses.poses.push_back(take_pose(p));
    f.points.resize(n_points);
    for (auto& pt : f.points) {
      pt.x = take<float>(p), pt.y = take<float>(p), pt.z = take<float>(p);
      pt.intensity = take<float>(p), pt.t = take<float>(p);
    }

    const std::vector<Track> tracks = detector->process(f);  // <- your detector here

    // Answer: 32-byte header, then 104 bytes per detection.
    std::string out;
    out.append("SDET", 4);
    put<uint32_t>(out, kVersion);
    put<uint64_t>(out, index);
    put<double>(out, f.stamp);  // echo the frame's stamp
    put<uint32_t>(out, static_cast<uint32_t>(tracks.size()));
    put<uint32_t>(out, 0);  // reserved
    for (const auto& t : tracks) {
      put<uint32_t>(out, t.id);
      put<uint32_t>(out, 3);  // flags: 1 box valid, 2 velocity valid
      for (int i = 0; i < 3; ++i) put<double>(out, t.position[i]);
      for (int i = 0; i < 3; ++i) put<double>(out, t.velocity[i]);
      for (int i = 0; i < 3; ++i) put<double>(out, t.box_min[i]);
      for (int i = 0; i < 3; ++i) put<double>(out, t.box_max[i]);
    }
    if (std::fwrite(out.data(), 1, out.size(), stdout) != out.size()) return 1;
    std::fflush(stdout);
  }
}
