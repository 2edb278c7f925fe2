// storm dataset / storm train: GridNet's training data from the simulator, and training it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>
#include <sstream>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "cli/cli.hpp"
#include "cli/dataset.hpp"
#include "cli/options.hpp"
#include "harness/progress.hpp"
#include "harness/source.hpp"
#include "harness/suite.hpp"
#include "models/bev.hpp"
#include "models/dataset.hpp"
#include "models/train.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "scenarios/yaml_reader.hpp"
#include "common/atomic_file.hpp"
#include "sim/writers.hpp"

namespace storm::cli {

using namespace harness;

namespace fs = std::filesystem;

namespace {

struct RecipeEntry {
  std::string split, scenario;
  uint64_t seed = 0;
};
struct Recipe {
  std::string name;
  double seconds = 0;  // 0: each scenario's duration
  std::string target = "footprint";  // footprint: every moving actor's xy box; visible: cells of its returns
  std::vector<RecipeEntry> entries;
};

Recipe load_recipe(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the file", file));
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::ParserException& e) {
    scenarios::fail({file, e.mark.line + 1}, "YAML syntax error: " + e.msg);
  }
  const scenarios::detail::Reader r(file);
  r.only_keys(root, {"name", "description", "seconds", "target", "splits"}, "the recipe");
  Recipe rec;
  if (const auto n = scenarios::detail::Reader::get(root, "name")) rec.name = r.string(n, "name");
  rec.seconds = r.number(root, "seconds", "seconds", 0.0, 0.0, 3600.0, "s");
  if (const auto t = scenarios::detail::Reader::get(root, "target")) {
    rec.target = r.string(t, "target");
    if (rec.target != "footprint" && rec.target != "visible")
      r.fail_at(t, fmt::format("target '{}': allowed footprint (every moving actor's xy box) or visible (the "
                               "cells of its returns in the scan)",
                               rec.target));
  }
  const auto splits = scenarios::detail::Reader::get(root, "splits");
  if (!splits) r.fail_at(root, "splits is required: train, val and test lists of {scenario, seeds}");
  r.only_keys(splits, {"train", "val", "test"}, "splits");
  const auto dir = fs::path(file).parent_path();
  for (const char* split : {"train", "val", "test"}) {
    const auto list = scenarios::detail::Reader::get(splits, split);
    if (!list) continue;
    r.require_sequence(list, fmt::format("splits.{}", split));
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string w = fmt::format("splits.{}[{}]", split, i);
      r.only_keys(list[i], {"scenario", "seeds"}, w);
      const auto sc = scenarios::detail::Reader::get(list[i], "scenario");
      const auto sd = scenarios::detail::Reader::get(list[i], "seeds");
      if (!sc || !sd) r.fail_at(list[i], w + " needs scenario and seeds");
      const std::string path = (dir / r.string(sc, w + ".scenario")).lexically_normal().string();
      if (!fs::exists(path)) r.fail_at(sc, fmt::format("{}.scenario: no such file ({})", w, path));
      r.require_sequence(sd, w + ".seeds");
      for (size_t k = 0; k < sd.size(); ++k)
        rec.entries.push_back(
            {split, path,
             static_cast<uint64_t>(r.integer(sd[k], fmt::format("{}.seeds[{}]", w, k), 0, INT64_MAX))});
    }
  }
  // No seed in two splits (the same layout would leak from training into evaluation).
  for (const auto& a : rec.entries)
    for (const auto& b : rec.entries)
      if (a.seed == b.seed && a.split != b.split)
        throw InputError(fmt::format("{}: seed {} is in both {} and {}: splits must not share seeds", file,
                                     a.seed, a.split, b.split));
  return rec;
}

// A scan's BEV target: the cells of the moving actors' returns (visible) or their boxes
// (footprint); actors faster than 0.2 m/s are the moving ones.
std::vector<uint8_t> target_of(const sim::Scan& scan, const models::BevConfig& bev, const Eigen::Vector2d& center,
                               const std::string& target) {
  if (target == "visible") {
    std::vector<uint32_t> moving;
    for (const auto& t : scan.truth)
      if (t.velocity.norm() > 0.2) moving.push_back(t.id);
    std::vector<Eigen::Vector3d> returns;
    for (const auto& p : scan.points)
      if (p.label != 0 && std::find(moving.begin(), moving.end(), p.label) != moving.end())
        returns.push_back(scan.T_world_sensor * Eigen::Vector3d(p.x, p.y, p.z));
    return models::visible_target_grid(bev, center, scan.T_world_sensor.translation(), returns);
  }
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  for (const auto& t : scan.truth)
    if (t.velocity.norm() > 0.2) boxes.emplace_back(t.box.min, t.box.max);  // moving actors only
  return models::target_grid(bev, center, boxes);
}

}  // namespace

std::vector<DatasetSequence> dataset_sequences(const std::string& recipe_file) {
  std::vector<DatasetSequence> out;
  for (const auto& e : load_recipe(recipe_file).entries)
    out.push_back({e.split, fmt::format("{}-s{}", scenarios::load_scenario(e.scenario).name, e.seed)});
  return out;
}

// storm dataset's options and help.
static VerbOptions dataset_verb_options() {
  VerbOptions opts(
      "storm dataset",
      "GridNet's training data: simulate each recipe entry (scenario x seed, per split) into\n"
      "OUT/<split>/<scenario>-s<seed>/ in the SemanticKITTI-MOS layout (velodyne/, labels/, poses.txt,\n"
      "times.txt, calib.txt) plus odometry.csv (body velocity), truth.csv (the objects) and bev/\n"
      "(the target grids, models/README.md). Complete sequences (poses.txt present) are kept, so an\n"
      "interrupted run resumes where it stopped.\n\n"
      "example:\n  storm dataset models/recipe.yaml --out data/gridnet\n");
  auto add = opts.add();
  add("out", "dataset folder", cxxopts::value<std::string>());
  add("seconds", "cut every sequence to this long (default: the recipe's)", cxxopts::value<double>());
  add("resume", "keep the complete sequences of an interrupted run (always done; accepted for scripts)");
  add("quiet", "no progress bar");
  add("shard", "write only shard I of N (0 <= I < N): the recipe's entries e with e mod N = I, into --out "
               "beside the other shards' (no recipe.yaml, bev.yaml: a run without --shard writes them)",
      cxxopts::value<std::string>());
  add("recipe", "recipe file", cxxopts::value<std::vector<std::string>>());
  opts.positional("recipe", "RECIPE.yaml");
  return opts;
}

int cmd_dataset(int argc, char** argv) {
  VerbOptions opts = dataset_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const std::string recipe_file = one_positional(r, "recipe", "name one recipe file (models/recipe.yaml)");
  if (!r.count("out")) throw UsageError("--out DIR is required");
  const Recipe rec = load_recipe(recipe_file);
  const fs::path out = r["out"].as<std::string>();
  const auto shard = r.count("shard") ? harness::parse_shard(r["shard"].as<std::string>())
                                      : std::pair<size_t, size_t>{0, 1};
  const bool sharded = r.count("shard") > 0;
  common::ensure_writable_dir(out);
  // A killed run's half-written files, never under final names. Shards share the folder: each
  // cleans only its own sequences' folders, never another shard's files in flight.
  if (!sharded) common::remove_stale_temporaries(out);
  const models::BevConfig bev;
  double seconds = r.count("seconds") ? r["seconds"].as<double>() : rec.seconds;
  size_t kept = 0, written = 0;
  std::map<std::string, size_t> scans_per_split;
  Progress bar("dataset", rec.entries.size(), !r.count("quiet"));
  for (size_t index = 0; index < rec.entries.size(); ++index) {
    const RecipeEntry& e = rec.entries[index];
    if (!harness::in_shard(index, shard)) {
      bar.advance();
      continue;
    }
    auto built = scenarios::build_scenario(scenarios::load_scenario(e.scenario), e.seed);
    const double dur = seconds > 0 ? std::min(seconds, built.spec.duration) : built.spec.duration;
    const auto frames = static_cast<uint64_t>(std::floor(dur * built.sim_config.sensor.frame_rate + 1e-9));
    scans_per_split[e.split] += frames;
    const fs::path dir = out / e.split / fmt::format("{}-s{}", built.spec.name, e.seed);
    if (fs::exists(dir / "poses.txt")) {
      ++kept;
      bar.advance();
      continue;
    }
    if (sharded && fs::exists(dir)) common::remove_stale_temporaries(dir);
    sim::Simulator simulator(built.world, built.rig, built.sim_config);
    simulator.check_covers(frames);
    sim::SequenceWriter writer(dir, sim::ScanFormat::kitti);
    common::ensure_writable_dir(dir / "bev");
    for (uint64_t k = 0; k < frames; ++k) {
      const sim::Scan scan = simulator.scan(k);
      const Eigen::Vector2d center = models::grid_center(bev, scan.T_world_sensor.translation());
      const std::vector<uint8_t> grid = target_of(scan, bev, center, rec.target);
      common::write_file_atomic(dir / "bev" / fmt::format("{:06d}.bin", k), models::encode_target(grid));
      writer.write(scan);
    }
    writer.finish();  // poses.txt last: the sequence is complete
    ++written;
    bar.advance();
  }
  bar.finish();
  if (!sharded) {
    std::ifstream in(recipe_file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    common::write_file_atomic(out / "recipe.yaml", ss.str());
    common::write_file_atomic(
        out / "bev.yaml",
        fmt::format("# BEV target grids in <split>/<sequence>/bev/NNNNNN.bin: uint8, row-major\n"
                    "resolution: {}\ncells: {}\ncentre: sensor position snapped to the cell lattice\n"
                    "moving_speed: 0.2  # m/s: actors faster than this are dynamic\n"
                    "target: {}  # footprint: each moving actor's xy box; visible: the cells of its returns\n",
                    bev.resolution, bev.cells, rec.target));
  }
  size_t total = 0;
  for (const auto& [s, n] : scans_per_split) total += n;
  fmt::print("dataset {}: {} sequences written, {} kept from an earlier run; scans", out.string(), written,
             kept);
  for (const char* s : {"train", "val", "test"})
    fmt::print(" {} {} ({:.0f} %)", s, scans_per_split[s],
               total ? 100.0 * static_cast<double>(scans_per_split[s]) / static_cast<double>(total) : 0.0);
  fmt::print("\n");
  return 0;
}


}  // namespace storm::cli
