// storm train: GridNet trained on a dataset of storm dataset (models/README.md).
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
#include "cli/options.hpp"
#include "harness/progress.hpp"
#include "harness/source.hpp"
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

// storm train's options and help.
static VerbOptions train_verb_options() {
  VerbOptions opts(
      "storm train",
      "Train GridNet on a dataset of storm dataset (its train/ and val/ splits): Adam on the\n"
      "paper's loss (0.7 BCE + 0.3 Dice), validation every epoch, the best model written to\n"
      "--out, a checkpoint after every epoch (--resume continues from it). The test split is\n"
      "scored at the end.\n\n"
      "example:\n  storm train data/gridnet --out models/gridnet.pt --epochs 8\n");
  auto add = opts.add();
  add("out", "model file to write", cxxopts::value<std::string>()->default_value("models/gridnet.pt"));
  add("epochs", "passes over the training split", cxxopts::value<int>()->default_value("8"));
  add("batch", "samples per step", cxxopts::value<int>()->default_value("8"));
  add("lr", "Adam learning rate", cxxopts::value<double>()->default_value("0.001"));
  add("seed", "weights and shuffling", cxxopts::value<uint64_t>()->default_value("1"));
  add("threads", "LibTorch threads", cxxopts::value<int>()->default_value("2"));
  add("max-minutes", "stop after the epoch that passes this wall time", cxxopts::value<double>());
  add("resume", "continue from <out>.ckpt");
  add("init", "start from this model's weights, not random ones (fine-tuning on new data; the flags must make "
      "its network: --stride, --free-space, --unaligned)", cxxopts::value<std::string>());
  add("small-movers", "weigh the target cells of movers seen in fewer than N cells by N / cells (0: the paper's loss)",
      cxxopts::value<int>()->default_value("0"));
  add("small-weight", "the largest such weight", cxxopts::value<double>()->default_value("4"));
  add("thin-movers", "in this share of the training samples every actor keeps only 5-40 % of its returns "
      "(sparse movers: far, hidden, dark); 0: off", cxxopts::value<double>()->default_value("0"));
  add("shift-grid", "centre each training sample's grid up to this far (m, whole cells) from its sensor, the "
      "target moved with it, so the points' grid position stops telling their range; 0: off",
      cxxopts::value<double>()->default_value("0"));
  add("z-min", "m above the floor: the lowest point GridNet takes (default -0.5, all, or the --init model's; "
      "0.1: the floor's returns left out, which a Mid-360 at 0.5 m sees beyond 4 m in every cell; the model file "
      "records it, storm's gridnet.z_min overrides it)",
      cxxopts::value<double>());
  add("unaligned", "each scan of the history in the grid of its own sensor position, not the current one's "
      "(the comparison for the ego-aligned input; a model file says which it takes)");
  add("stride", "scans between two of GridNet's T = 3 (1: the last three; 3: 0.6 s of history at 10 Hz)",
      cxxopts::value<int>()->default_value("1"));
  add("free-space", "one more input channel per scan: the free space its rays cross at body height (a return "
      "where an earlier scan saw through is a mover's; a model file says whether it takes it)");
  add("quiet", "no progress bar");
  add("dataset", "dataset folder", cxxopts::value<std::vector<std::string>>());
  opts.positional("dataset", "DATASET");
  return opts;
}

// The flags of storm train as training options and the new network's configuration (checked).
static models::TrainOptions train_options(const cxxopts::ParseResult& r, models::GridNetConfig& config) {
  models::TrainOptions o;
  o.epochs = r["epochs"].as<int>();
  o.batch = r["batch"].as<int>();
  o.learning_rate = r["lr"].as<double>();
  o.seed = r["seed"].as<uint64_t>();
  o.threads = r["threads"].as<int>();
  o.resume = r.count("resume") > 0;
  if (r.count("init")) {
    o.init = r["init"].as<std::string>();
    if (!fs::is_regular_file(o.init)) throw InputError(fmt::format("--init {}: no such model file", o.init));
  }
  if (r.count("max-minutes")) o.max_minutes = r["max-minutes"].as<double>();
  if (r.count("unaligned")) config.aligned = 0;
  if (r.count("free-space")) config.bev.free_space = 1;
  // Fine-tuning keeps the model's lowest point unless --z-min names another.
  config.bev.z_min = z_min_flag(r).value_or(o.init.empty() ? config.bev.z_min : models::model_config(o.init).bev.z_min);
  config.stride = r["stride"].as<int>();
  if (config.stride < 1 || config.stride > 10)
    throw UsageError(fmt::format("--stride {}: allowed 1 .. 10 scans", config.stride));
  o.small_cells = r["small-movers"].as<int>();
  o.small_weight = r["small-weight"].as<double>();
  if (o.small_cells < 0 || o.small_cells > 1000)
    throw UsageError(fmt::format("--small-movers {}: allowed 0 (off) .. 1000 cells", o.small_cells));
  if (!(o.small_weight >= 1 && o.small_weight <= 100))
    throw UsageError(fmt::format("--small-weight {}: allowed 1 .. 100", o.small_weight));
  o.thin_movers = r["thin-movers"].as<double>();
  if (!(o.thin_movers >= 0 && o.thin_movers <= 1))
    throw UsageError(fmt::format("--thin-movers {}: allowed 0 (off) .. 1 (every sample)", o.thin_movers));
  o.shift_grid = r["shift-grid"].as<double>();
  if (!(o.shift_grid >= 0 && o.shift_grid <= models::kShiftGridMax))
    throw UsageError(fmt::format("--shift-grid {}: allowed 0 (off) .. {} m", o.shift_grid, models::kShiftGridMax));
  if (o.epochs < 1 || o.epochs > 1000)
    throw UsageError(fmt::format("--epochs {}: allowed 1 .. 1000", o.epochs));
  if (o.batch < 1 || o.batch > 256) throw UsageError(fmt::format("--batch {}: allowed 1 .. 256", o.batch));
  if (!(o.learning_rate > 0 && o.learning_rate < 1))
    throw UsageError(fmt::format("--lr {}: allowed (0, 1)", o.learning_rate));
  if (o.threads < 1 || o.threads > 256)
    throw UsageError(fmt::format("--threads {}: allowed 1 .. 256", o.threads));
  return o;
}

int cmd_train(int argc, char** argv) {
  VerbOptions opts = train_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  const std::string dataset = one_positional(r, "dataset", "name one dataset folder (storm dataset writes one)");
  models::GridNetConfig config;
  models::TrainOptions o = train_options(r, config);
  const std::string out = r["out"].as<std::string>();
  if (!fs::is_directory(fs::path(dataset) / "train"))
    throw InputError(fmt::format("{}: no train/ folder: not a dataset of storm dataset", dataset));
  {  // the model's folder must be writable before hours of training, not after the first epoch
    const fs::path parent = fs::path(out).parent_path();
    common::ensure_writable_dir(parent.empty() ? fs::path(".") : parent);
  }
  if (o.resume) {  // a killed run's half-written model or checkpoint (never under the final names)
    const fs::path dir = fs::path(out).parent_path().empty() ? fs::path(".") : fs::path(out).parent_path();
    common::remove_stale_temporaries(dir, fs::path(out).filename().string());
    common::remove_stale_temporaries(dir, fs::path(out).filename().string() + ".ckpt");
  }
  std::unique_ptr<Progress> bar;
  int epoch = 0;
  o.log = [&](const std::string& line) {
    if (bar) bar->finish();
    bar.reset();
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  const bool quiet = r.count("quiet") > 0;
  // Without a terminal (a background run writing a log) a line every 250 steps instead of the bar.
  const bool tty = ::isatty(2) == 1;
  auto t_epoch = std::chrono::steady_clock::now();
  o.progress = [&](int step, int steps, double loss) {
    if (quiet) return;
    if (step == 1) {
      ++epoch;
      t_epoch = std::chrono::steady_clock::now();
    }
    if (!tty) {
      if (step % 250 == 0 || step == steps) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_epoch).count();
        fmt::print("epoch {} step {}/{}: train loss {:.4f}, {:.1f} samples/s\n", epoch, step, steps, loss,
                   s > 0 ? step * o.batch / s : 0.0);
        std::fflush(stdout);
      }
      return;
    }
    if (!bar) bar = std::make_unique<Progress>(fmt::format("epoch {}", epoch), static_cast<uint64_t>(steps), true);
    bar->set_label(fmt::format("epoch {} loss {:.4f}", epoch, loss));
    bar->advance();
  };
  const auto rep = models::train_gridnet(dataset, out, o, config);
  fmt::print(
      "trained {} parameters, {} epochs in {:.1f} min ({:.1f} samples/s); best epoch {}: val IoU {:.3f} "
      "precision {:.3f} recall {:.3f}; written {}\n",
      rep.parameters, rep.epochs_run, rep.wall_s / 60, rep.samples_per_s, rep.best_epoch, rep.best_val.iou,
      rep.best_val.precision, rep.best_val.recall, out);
  if (fs::is_directory(fs::path(dataset) / "test")) {
    auto model = models::GridNet::load(out);
    const auto t = models::evaluate_gridnet(model, (fs::path(dataset) / "test").string());
    fmt::print("test split: IoU {:.3f} precision {:.3f} recall {:.3f} (cells at 0.5)\n", t.iou, t.precision,
               t.recall);
  }
  return 0;
}

}  // namespace storm::cli
