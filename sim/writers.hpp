#pragma once
// Scan writers: PCD (binary or binary_compressed, through PCL) and a SemanticKITTI-style sequence. The formats are documented in
// sim/README.md ("Output formats").
#include <filesystem>
#include <string>

#include "sim/scan.hpp"

namespace storm::sim {

/// PCD v0.7 with fields x y z intensity t label (float32 x5, uint32), sensor frame, written by
/// PCL's writer (common/pcd.hpp): DATA binary, or binary_compressed with `compressed`.
std::string encode_pcd(const Scan& scan, bool compressed = false);
/// velodyne/NNNNNN.bin: float32 x y z intensity (intensity scaled to 0..1), sensor frame.
std::string encode_kitti_bin(const Scan& scan);
/// labels/NNNNNN.label: uint32 per point, semantic (9 static, 251 moving) | instance id << 16.
std::string encode_kitti_label(const Scan& scan);
/// KITTI pose line: the 3x4 top rows of T, row-major, space separated.
std::string kitti_pose_line(const Pose& T);

enum class ScanFormat { kitti, pcd, pcd_compressed };
/// "kitti" | "pcd" | "pcd-compressed", else invalid_argument.
ScanFormat parse_scan_format(const std::string& name);

/// Writes a sequence of scans into a folder. Every file is written through a temporary name; the
/// per-sequence files (poses.txt, times.txt, calib.txt, odometry.csv, truth.csv) are written by
/// finish(), so a folder without poses.txt is an interrupted run, never a complete-looking one;
/// finish() also removes scan files of an earlier, longer run into the same folder.
class SequenceWriter {
 public:
  SequenceWriter(std::filesystem::path dir, ScanFormat format);
  void write(const Scan& scan);
  void finish();
  [[nodiscard]] size_t scans_written() const { return count_; }

 private:
  std::filesystem::path dir_;
  ScanFormat format_;
  size_t count_ = 0;
  std::string poses_, times_, odometry_, truth_;
};

}  // namespace storm::sim
