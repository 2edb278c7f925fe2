// The replay readers: a SemanticKITTI-style folder (velodyne/000000.bin, labels/000000.label,
// poses.txt, times.txt, truth.csv) and a PCD folder (000000.pcd, odometry.csv, truth.csv), from one
// input split at "\n----\n" into those seven parts. Every frame is read; bad input is an InputError naming the file and line.
#include <cstdint>
#include <filesystem>

#include "fuzz_util.hpp"
#include "harness/source.hpp"

namespace fs = std::filesystem;
using namespace storm;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto p = fuzz::parts(data, size, 7);
  const fs::path k = fuzz::scratch() / "kitti", c = fuzz::scratch() / "pcd";
  fs::remove_all(k);
  fs::remove_all(c);
  fs::create_directories(k / "velodyne");
  fs::create_directories(k / "labels");
  fs::create_directories(c);
  fuzz::write(k / "velodyne" / "000000.bin", p[0]);
  fuzz::write(k / "labels" / "000000.label", p[1]);
  fuzz::write(k / "poses.txt", p[2]);
  fuzz::write(k / "times.txt", p[3]);
  fuzz::write(k / "truth.csv", p[4]);
  fuzz::write(c / "000000.pcd", p[5]);
  fuzz::write(c / "odometry.csv", p[6]);
  fuzz::write(c / "truth.csv", p[4]);
  for (const auto& dir : {k, c}) try {
      harness::SourceInfo info;
      auto src = harness::recorded_source(dir, info);
      for (uint64_t i = 0; i < src->frames() && i < 4; ++i) (void)src->get(i);
    } catch (const harness::InputError&) {
    }
  return 0;
}
