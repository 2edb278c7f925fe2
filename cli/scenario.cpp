// storm scenario check | show: validate scenario and suite files, draw a scenario's top view.
#include <fmt/format.h>
#include <cxxopts.hpp>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "scenarios/topview.hpp"

namespace storm::cli {

using namespace harness;

namespace {

std::string summary(const scenarios::BuiltScenario& b) {
  size_t humans = 0, quads = 0, boxes = 0;
  for (const auto& a : b.spec.actors) (a.kind == "human" ? humans : a.kind == "quadcopter" ? quads : boxes)++;
  return fmt::format(
      "{}: {:.0f} x {:.0f} x {:.0f} m room, {} obstacles, {} people, {} quadcopters, {} boxes, {:.0f} s "
      "({} scans), seed {}",
      b.spec.name, b.spec.room.size[0], b.spec.room.size[1], b.spec.room.size[2], b.obstacles.size(), humans,
      quads, boxes, b.spec.duration, b.frames(), b.spec.seed);
}

// storm scenario check's options and help.
static VerbOptions check_verb_options() {
  VerbOptions opts(
      "storm scenario check",
      "Validate scenario and suite files: syntax, keys, types, ranges, and the world they build\n"
      "(obstacles fit, waypoints reachable, flights clear). Exits 1 if any file fails.\n\n"
      "example:\n  storm scenario check scenarios/paper/*.yaml scenarios/suites/ci.yaml\n");
  opts.add()("files", "files",
                                                 cxxopts::value<std::vector<std::string>>());
  opts.positional("files", "FILE...");
  return opts;
}

int check(int argc, char** argv) {
  VerbOptions opts = check_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (!r.count("files")) throw UsageError("name at least one scenario or suite file");
  int failed = 0;
  for (const auto& f : r["files"].as<std::vector<std::string>>()) {
    try {
      if (scenarios::is_suite_file(f)) {
        const auto suite = scenarios::load_suite(f);
        for (const auto& job : suite.jobs)
          scenarios::build_scenario(scenarios::load_scenario(job.scenario_path));
        fmt::print("ok   {}: suite {}, {} jobs x {} seeds x {} detectors\n", f, suite.name, suite.jobs.size(),
                   std::max<size_t>(1, suite.seeds.size()), suite.detectors.size());
      } else {
        fmt::print("ok   {}: {}\n", f, summary(scenarios::build_scenario(scenarios::load_scenario(f))));
      }
    } catch (const std::exception& e) {
      ++failed;
      fmt::print(stderr, "FAIL {}\n", e.what());
    }
  }
  return failed ? 2 : 0;  // a bad scenario file is bad input
}

// storm scenario show's options and help.
static VerbOptions show_verb_options() {
  VerbOptions opts(
      "storm scenario show",
      "Describe a scenario and draw its top view: room, obstacles, sensor and every actor's path\n"
      "over the whole duration.\n\nexample:\n  storm scenario show scenarios/paper/humans_31.yaml "
      "--png top.png\n");
  opts.add()("png", "write the top view to this PNG file", cxxopts::value<std::string>())(
      "seed", "replace the scenario's seed", cxxopts::value<uint64_t>())(
      "file", "scenario file", cxxopts::value<std::string>());
  opts.positional("file", "FILE");
  return opts;
}

int show(int argc, char** argv) {
  VerbOptions opts = show_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (!r.count("file")) throw UsageError("name a scenario file");
  const std::optional<uint64_t> seed = seed_flag(r);
  const auto built = scenarios::build_scenario(scenarios::load_scenario(r["file"].as<std::string>()), seed);
  fmt::print("{}\n", summary(built));
  for (const auto& o : built.obstacles)
    fmt::print("  {:<12} {:<7} at [{:6.2f}, {:6.2f}] yaw {:6.1f} deg, {:.2f} x {:.2f} x {:.2f} m\n", o.name,
               o.kind, o.footprint.center.x(), o.footprint.center.y(), o.footprint.yaw * sim::kRadToDeg,
               2 * o.footprint.half.x(), 2 * o.footprint.half.y(), o.height);
  for (uint32_t id = 1; id <= built.world.bodies().size(); ++id) {
    const auto& b = built.world.body(id);
    const auto box = built.world.body_bounds(id, std::max(0.0, b.appear));
    double travelled = 0, peak = 0;
    sim::Vec3 last = box.center();
    for (double t = std::max(0.0, b.appear) + 0.1; t <= built.spec.duration; t += 0.1) {
      const sim::Vec3 c = built.world.body_bounds(id, t).center();
      travelled += (c - last).head<2>().norm();
      peak = std::max(peak, (c - last).norm() / 0.1);
      last = c;
    }
    fmt::print(
        "  actor {} {:<14} {:<10} from {:.1f} s, {} parts, box {:.2f} x {:.2f} x {:.2f} m, travels {:.1f} m "
        "(peak {:.1f} m/s)\n",
        id, b.name, b.kind, std::max(0.0, b.appear), b.parts.size(), box.size().x(), box.size().y(),
        box.size().z(), travelled, peak);
  }
  if (r.count("png")) {
    scenarios::write_top_view(built, r["png"].as<std::string>());
    fmt::print("top view written to {}\n", r["png"].as<std::string>());
  }
  return 0;
}

}  // namespace

int cmd_scenario(int argc, char** argv) {
  const std::string what = argc >= 2 ? argv[1] : "";
  if (what == "check") return check(argc - 1, argv + 1);
  if (what == "show") return show(argc - 1, argv + 1);
  if (what == "--help" || what == "-h" || what.empty()) {
    fmt::print(
        "usage: storm scenario <check|show> ...\n\n  check FILE...        validate scenario and suite files\n"
        "  show FILE [--png P]  describe a scenario, draw its top view\n\nexample:\n"
        "  storm scenario check scenarios/paper/*.yaml\n  storm scenario show "
        "scenarios/stress/quad_weave.yaml --png top.png\n");
    return what.empty() ? 2 : 0;
  }
  throw UsageError(fmt::format("unknown scenario command '{}': allowed check, show", what));
}

}  // namespace storm::cli
