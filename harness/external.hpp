#pragma once
// Detectors outside the harness, behind detector::Detector so that run_job scores them exactly like
// the built-in ones: a program speaking the exec protocol on its stdin and stdout
// (`--detector exec:PATH[:ARGS]`, protocol in harness/README.md), and detections recorded offline
// in a CSV file (`storm score`).
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "detector/detector.hpp"
#include "harness/result.hpp"

namespace storm::harness {

/// An external detector broke the protocol: crashed, hung past its timeout, wrote malformed output
/// or answered for another frame. The message names the detector, the frame, what was expected and
/// what came. It fails the job (exit 1), never the harness.
struct ExternalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr uint32_t kExecProtocolVersion = 1;

struct ExecSpec {
  std::string program;  // a path, or a bare name looked up in PATH
  std::vector<std::string> args;
  double frame_timeout = 10;  // s from sending a frame to the end of its answer
  double start_timeout = 60;  // s from starting the program to its hello line
};

bool is_exec_name(const std::string& name);
/// "exec:PATH[:ARGS]" (ARGS split at spaces) -> spec. A relative PATH with a '/' is taken from
/// `base` (a suite file's folder) when given, else from the working folder. Throws InputError when
/// PATH is empty or not an executable file.
ExecSpec parse_exec(const std::string& name, const std::filesystem::path& base = {});
/// Starts the program and reads its hello line; throws ExternalError when it cannot.
std::unique_ptr<detector::Detector> make_exec_detector(const std::string& name, const ExecSpec& spec);

/// Detections a user's system produced offline: CSV with a header naming at least stamp,id,x,y,z
/// (world frame, m; stamp in s, the scan's stamp), optionally vx,vy,vz and
/// min_x,min_y,min_z,max_x,max_y,max_z; other columns (frame, ...) are ignored.
struct RecordedDetections {
  std::string file;
  std::vector<std::pair<double, std::vector<detector::Track>>> frames;  // by stamp, ascending
  std::vector<bool> used;                                               // per entry of `frames`
  size_t rows = 0;
  [[nodiscard]] size_t unused_rows() const;
};
/// Throws InputError naming the file, line and column of a bad value or a missing column.
std::shared_ptr<RecordedDetections> read_detections_csv(const std::string& file);
/// Each frame gets the recorded detections whose stamp is within `tolerance` s of its stamp.
std::unique_ptr<detector::Detector> make_recorded_detector(const std::string& name,
                                                           std::shared_ptr<RecordedDetections> recorded,
                                                           double tolerance);

/// The CSV that read_detections_csv reads (frame,stamp,id,x,y,z,vx,vy,vz,min_*,max_*), exact
/// (shortest round-trip decimals), so that scoring it again reproduces the run.
std::string detections_csv(const std::vector<FrameDetections>& frames);

}  // namespace storm::harness
