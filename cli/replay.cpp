// storm replay: detectors on a recorded sequence (SemanticKITTI-style or PCD), scored when it has truth.
#include <optional>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/job.hpp"
#include "cli/options.hpp"

namespace storm::cli {

using namespace harness;

// storm replay's options and help.
static VerbOptions replay_verb_options() {
  VerbOptions opts(
      "storm replay",
      "Run detectors on a recorded sequence, real or simulated: a SemanticKITTI-style folder\n"
      "(velodyne/*.bin, poses.txt, times.txt, optional odometry.csv for the body velocity) or a\n"
      "folder of PCD files with odometry.csv or poses.csv (columns stamp,x,y,z,qw,qx,qy,qz[,vx_body,\n"
      "vy_body,vz_body]). With a truth.csv (sim/README.md) it scores; otherwise --out gets the tracks\n"
      "per frame.\n\n"
      "examples:\n  storm simulate scenarios/ci/human_04_short.yaml --out out/rec\n"
      "  storm replay out/rec --detector storm-ng\n");
  auto add = opts.add();
  add_job_flags(add, "storm-ng");
  add("dir", "recording folder", cxxopts::value<std::vector<std::string>>());
  opts.positional("dir", "DIR");
  return opts;
}

int cmd_replay(int argc, char** argv) {
  VerbOptions opts = replay_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const std::string dir = one_positional(r, "dir", "name one recording folder");
  SourceInfo info;
  auto src = recorded_source(dir, info);
  return run_and_report(*src, info, r, "replay");
}

}  // namespace storm::cli
