// GridNet: pillarisation, the loss, training and fine-tuning, the model file (the shipped
// weights on a rendered scene: test_gridnet_shipped.cpp; the training-only sample transforms:
// test_gridnet_train.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>


#include "detector/detector.hpp"
#include "harness/frame_from_scan.hpp"
#include "models/bev.hpp"
#include "models/dataset.hpp"
#include "models/gridnet.hpp"
#include "models/train.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "gridnet_helpers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using Eigen::Vector2d;
using Eigen::Vector3d;

TEST_CASE("LibTorch's configuration (the BLAS in use shows in CI logs)", "[gridnet]") {
  const std::string cfg = models::torch_config();
  std::cout << cfg << "\n";
  CHECK(cfg.find("PyTorch built with") != std::string::npos);
}

TEST_CASE("pillarisation: each point's features land in its cell", "[gridnet]") {
  models::BevConfig c;  // 0.2 m, 112 cells: the grid spans [-11.2, 11.2) around the centre
  models::ScanInput s;
  s.T_world_sensor.translation() = Vector3d(1.0, 2.0, 0.5);
  // Two points in one cell, one in another, one too close to the sensor, one outside the grid.
  s.points = {{0.05f, 0.05f, 0.5f, 100.f},
              {0.15f, 0.1f, 0.7f, 200.f},
              {-2.9f, 0.05f, 0.0f, 50.f},
              {0.1f, 0.1f, 0.1f, 10.f},
              {20.0f, 0.0f, 0.0f, 5.f}};
  const Vector2d center(1.0, 2.0);
  const auto p = models::pillarize(c, s, center);
  REQUIRE(p.pillars == 2);
  // World (1.05, 2.05) is 0.05 m from the centre in x and y: column and row 56.
  const int64_t cell_a = 56 * 112 + 56, cell_b = 56 * 112 + 41;  // world x -1.9: 2.9 m left, 15 cells
  CHECK(p.cells[0] == cell_b);                                   // ascending cell order
  CHECK(p.cells[1] == cell_a);
  const size_t P = 2, N = 16;
  const auto f = [&](int feature, size_t point, size_t pillar) {
    return p.features[(static_cast<size_t>(feature) * N + point) * P + pillar];
  };
  CHECK(f(0, 0, 1) == Approx(0.1 * 0.05));          // x in the grid frame, scaled 0.1
  CHECK(f(2, 1, 1) == Approx(0.5 * 1.2));           // world z 1.2, scaled 0.5
  CHECK(f(3, 1, 1) == Approx(200.0 / 255.0));       // intensity
  CHECK(f(4, 0, 1) == Approx(5.0 * (0.05 - 0.1)));  // offset from the pillar's mean x (0.1)
  CHECK(f(7, 0, 1) == Approx(5.0 * (0.05 - 0.1)));  // offset from the cell centre x (0.1)
  CHECK(p.mask[0 * P + 1] == 1.f);
  CHECK(p.mask[1 * P + 1] == 1.f);
  CHECK(p.mask[2 * P + 1] == 0.f);  // a pillar of two points
  CHECK(p.mask[1 * P + 0] == 0.f);
  CHECK(models::cell_center(c, center, cell_a).isApprox(Vector2d(1.1, 2.1)));
  // The target: the cells under a moving box's footprint, and back to detections.
  const auto t = models::target_grid(c, center, {{Vector3d(1.0, 2.0, 0), Vector3d(1.35, 2.15, 1.7)}});
  size_t on = 0;
  for (auto v : t) on += v;
  CHECK(on == 2);  // centres (1.1, 2.1) and (1.3, 2.1)
  // The visible target: only the cells holding the mover's returns, in the scan's z band and
  // beyond min_range of the sensor.
  const Vector3d sensor(1.0, 2.0, 0.5);
  const auto v = models::visible_target_grid(
      c, center, sensor,
      {Vector3d(1.05, 2.05, 1.0), Vector3d(1.15, 2.1, 0.4), Vector3d(1.3, 2.1, 5.0), Vector3d(1.1, 2.1, 0.55)});
  on = 0;
  for (auto x : v) on += x;
  CHECK(on == 1);  // (1.3, 2.1) is above z_max; (1.1, 2.1, 0.55) is 0.12 m from the sensor but shares the cell
  CHECK(v[static_cast<size_t>(cell_a)] == 1);
  std::vector<float> prob(t.begin(), t.end());
  const auto dets = models::dynamic_cells_to_detections(c, center, prob, 0.5f);
  REQUIRE(dets.size() == 1);
  CHECK(dets[0].isApprox(Vector2d(1.2, 2.1)));
}

TEST_CASE("the loss equals a hand computation on 2 x 2 cells", "[gridnet]") {
  // logits 0, 2, -1, 3; targets 1, 0, 0, 1; the last cell masked out; positive weight 5.
  const std::vector<float> z = {0.f, 2.f, -1.f, 3.f}, y = {1.f, 0.f, 0.f, 1.f};
  const std::vector<uint8_t> m = {1, 1, 1, 0};
  const auto sig = [](double v) { return 1 / (1 + std::exp(-v)); };
  const double bce = (5 * -std::log(sig(0)) - std::log(1 - sig(2)) - std::log(1 - sig(-1))) / 3;
  const double inter = sig(0) * 1, psum = sig(0) + sig(2) + sig(-1), ysum = 1;
  const double dice = (2 * inter + 1) / (psum + ysum + 1);
  CHECK(models::bev_loss(z, y, m, 5.0) == Approx(0.7 * bce + 0.3 * (1 - dice)).epsilon(1e-6));
}

TEST_CASE("GridNet overfits one tiny batch, and save -> load gives identical outputs", "[gridnet]") {
  models::set_torch_threads(1);
  auto c = test::tiny_gridnet();
  SECTION("the convolutional LSTM (the default)") { c.temporal = 1; }
  SECTION("the flat LSTM of the first model") { c.temporal = 0; }
  models::GridNet net(c, 7);
  // Two samples of 3 scans: a "person" column of points moving 0.5 m per scan past a wall.
  std::vector<std::vector<models::Pillars>> pil(2);
  std::vector<std::vector<Vector3d>> vel(2, std::vector<Vector3d>(3, Vector3d::Zero()));
  std::vector<float> target;
  for (int s = 0; s < 2; ++s) {
    const Vector2d center(0, 0);
    for (int t = 0; t < 3; ++t) {
      models::ScanInput in;
      for (int k = 0; k < 20; ++k)
        in.points.push_back({-3.0f, -2.0f + 0.2f * static_cast<float>(k), 0.5f, 80.f});  // the wall
      const float x = (s ? -1.5f : 1.0f) + 0.5f * static_cast<float>(t);
      for (int k = 0; k < 6; ++k) in.points.push_back({x, 1.0f, 0.3f * static_cast<float>(k), 120.f});
      pil[static_cast<size_t>(s)].push_back(models::pillarize(c.bev, in, center));
      if (t == 2) {
        const auto g =
            models::target_grid(c.bev, center, {{Vector3d(x - 0.2, 0.8, 0), Vector3d(x + 0.2, 1.2, 1.7)}});
        target.insert(target.end(), g.begin(), g.end());
      }
    }
  }
  models::Batch b = models::make_batch(c.bev, pil, vel);
  b.target = target;
  const auto stats0 = net.loss(b);
  const double first = stats0.loss;
  b.weight.assign(b.target.size(), 2.f);  // per-cell weights scale each cell's BCE (small movers)
  CHECK(net.loss(b).bce == Approx(2 * stats0.bce).epsilon(1e-5));
  b.weight.clear();
  for (int step = 0; step < 300; ++step) net.train_step(b, 3e-3);
  const double last = net.loss(b).loss;
  INFO("loss " << first << " -> " << last);
  CHECK(last < 0.1 * first);
  const auto before = net.predict(b);
  const auto dir = test::temp_dir("gridnet");
  net.save((dir / "m.pt").string(), "a card");
  auto back = models::GridNet::load((dir / "m.pt").string());
  CHECK(back.card() == "a card");
  CHECK(back.parameters() == net.parameters());
  CHECK(back.predict(b) == before);
  // Training is deterministic for a seed and a thread count: the same steps give the same weights.
  models::GridNet twin(c, 7);
  for (int step = 0; step < 300; ++step) twin.train_step(b, 3e-3);
  CHECK(twin.predict(b) == before);
  // The trained cells: the person's cell is dynamic, the wall's is not.
  const int64_t person = models::cell_of(c.bev, {0, 0}, {2.0, 1.0}),
                wall = models::cell_of(c.bev, {0, 0}, {-3.0, 0.0});
  CHECK(before[0][static_cast<size_t>(person)] > 0.5f);
  CHECK(before[0][static_cast<size_t>(wall)] < 0.5f);
}

TEST_CASE("model files: missing, truncated or foreign files are clear errors", "[gridnet][errors]") {
  const auto dir = test::temp_dir("gridnet-bad");
  CHECK_THROWS_WITH(models::GridNet::load((dir / "none.pt").string()), Catch::Contains("no such model file"));
  models::GridNet net(test::tiny_gridnet(), 1);
  net.save((dir / "m.pt").string());
  const std::string bytes = test::read_file(dir / "m.pt");
  test::write_text(dir / "cut.pt", bytes.substr(0, bytes.size() / 2));
  CHECK_THROWS_WITH(models::GridNet::load((dir / "cut.pt").string()),
                    Catch::Contains("not a GridNet model file"));
  test::write_text(dir / "text.pt", "hello");
  CHECK_THROWS_AS(models::GridNet::load((dir / "text.pt").string()), models::ModelError);
  // A damaged configuration entry, and one that does not match the weights (cells 24, not 16).
  const auto with_config = [&](const std::string& name, const std::string& text) {
    test::write_text(dir / name, models::model_file(text, net.archive()));
    return (dir / name).string();
  };
  const std::string good =
      "resolution=0.5 cells=16 max_points=4 z_min=-0.5 z_max=2.5 min_range=0.5 radius=4 history=3 "
      "pfn_channels=8 latent_channels=4 velocity_features=4 lstm_hidden=16";
  CHECK(models::GridNet::load(with_config("same.pt", "storm-gridnet/2 " + good + " temporal=1")).parameters() ==
        net.parameters());
  // A file without the key holds the flat LSTM (the first shipped model's), and loads as one.
  auto flat_cfg = test::tiny_gridnet();
  flat_cfg.temporal = 0;
  models::GridNet flat(flat_cfg, 1);
  test::write_text(dir / "flat.pt", models::model_file("storm-gridnet/2 " + good, flat.archive()));
  CHECK(models::GridNet::load((dir / "flat.pt").string()).parameters() == flat.parameters());
  CHECK(models::GridNet::load((dir / "flat.pt").string()).config().temporal == 0);
  CHECK_THROWS_WITH(models::GridNet::load(with_config("t2.pt", "storm-gridnet/2 " + good + " temporal=2")),
                    Catch::Contains("temporal = 2: allowed 0 (flat LSTM) or 1 (convolutional LSTM)"));
  CHECK_THROWS_WITH(models::GridNet::load(with_config("v9.pt", "storm-gridnet/9 " + good)),
                    Catch::Contains("v9.pt: format 'storm-gridnet/9': expected storm-gridnet/2"));
  CHECK_THROWS_WITH(models::GridNet::load(with_config("key.pt", "storm-gridnet/2 cells=16 colour=3")),
                    Catch::Contains("key.pt: unknown configuration key 'colour'"));
  CHECK_THROWS_WITH(models::GridNet::load(with_config("eq.pt", "storm-gridnet/2 cells")),
                    Catch::Contains("eq.pt: bad configuration entry 'cells'"));
  CHECK_THROWS_WITH(models::GridNet::load(with_config("nan.pt", "storm-gridnet/2 cells=nan")),
                    Catch::Contains("nan.pt: configuration entry 'cells=nan': not a number within +-1e6"));
  CHECK_THROWS_WITH(models::GridNet::load(with_config("odd.pt", "storm-gridnet/2 cells=20")),
                    Catch::Contains("odd.pt: gridnet: cells = 20: allowed a multiple of 8"));
  CHECK_THROWS_WITH(models::GridNet::load(with_config("big.pt", "storm-gridnet/2 cells=1024 lstm_hidden=4096")),
                    Catch::Contains("allowed up to 200 M"));
  std::string other = "storm-gridnet/2 " + good + " temporal=1";
  other.replace(other.find("lstm_hidden=16"), 14, "lstm_hidden=12");  // the state's channels
  CHECK_THROWS_WITH(models::GridNet::load(with_config("shape.pt", other)),
                    Catch::Contains("shape.pt: weights do not match the configuration"));
  // The header guards the archive: truncation, a flipped byte, another header are caught before
  // LibTorch reads anything.
  CHECK_THROWS_WITH(models::GridNet::load((dir / "cut.pt").string()),
                    Catch::Contains("the header announces") && Catch::Contains("the file holds"));
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  test::write_text(dir / "flip.pt", flipped);
  CHECK_THROWS_WITH(models::GridNet::load((dir / "flip.pt").string()),
                    Catch::Contains("flip.pt: a damaged model file: its SHA-256 is"));
  test::write_text(dir / "v2.pt", "STORM-GRIDNET-FILE 2" + bytes.substr(bytes.find('\n')));
  CHECK_THROWS_WITH(models::GridNet::load((dir / "v2.pt").string()), Catch::Contains("no 'STORM-GRIDNET-FILE 1' header"));
  // A changed configuration (resolution 0.5 -> 0.6: same shapes, other metres) fails the checksum.
  std::string res = bytes;
  res.replace(res.find("resolution=0.5"), 14, "resolution=0.6");
  test::write_text(dir / "res.pt", res);
  CHECK_THROWS_WITH(models::GridNet::load((dir / "res.pt").string()), Catch::Contains("res.pt: a damaged model file"));
  // Found by fuzz_model (tests/fuzz/regressions/model): archives with damaged TorchScript code.
  // One made LibTorch throw torch::jit::ErrorReport (not a c10::Error, so it escaped load and
  // ended the program), the other crashed LibTorch's parser (SEGV). Without the header neither
  // reaches LibTorch now; sealed with a correct header (a crafted file), the first is a ModelError.
  const std::string regressions = std::string(STORM_SOURCE_DIR) + "/tests/fuzz/regressions/model/";
  for (const char* name : {"damaged_code_crash-dda3042a", "torch_segv_crash-78016758"})
    CHECK_THROWS_WITH(models::GridNet::load(regressions + name), Catch::Contains("a bare LibTorch archive"));
  const std::string code = test::read_file(regressions + "damaged_code_crash-dda3042a");
  test::write_text(dir / "sealed.pt", models::model_file("storm-gridnet/2 " + good, code));
  CHECK_THROWS_WITH(models::GridNet::load((dir / "sealed.pt").string()),
                    Catch::Contains("sealed.pt: not a GridNet model file") && Catch::Contains("Unknown type name"));
  // --detector storm without a usable model is an error, never a silent storm-ng.
  detector::DetectorConfig cfg = detector::default_config("storm");
  cfg.gridnet.model = (dir / "cut.pt").string();
  CHECK_THROWS_WITH(detector::make_detector("storm", cfg), Catch::Contains("detector 'storm' needs GridNet"));
}

TEST_CASE("storm dataset writes the SemanticKITTI-MOS layout with BEV targets, and resumes",
          "[gridnet][dataset]") {
  const auto dir = test::temp_dir("dataset");
  const std::string src = STORM_SOURCE_DIR;
  test::write_text(dir / "recipe.yaml",
                   "name: tiny\nseconds: 1.0\nsplits:\n  train:\n    - {scenario: " + src +
                       "/scenarios/ci/human_04_short.yaml, seeds: [5]}\n  val:\n"
                       "    - {scenario: " +
                       src + "/scenarios/ci/human_04_short.yaml, seeds: [6]}\n");
  auto [rc, out] =
      test::shell("dataset " + (dir / "recipe.yaml").string() + " --quiet --out " + (dir / "d").string());
  REQUIRE(rc == 0);
  CHECK(out.find("2 sequences written, 0 kept") != std::string::npos);
  CHECK(out.find("train 10 (50 %) val 10 (50 %) test 0 (0 %)") != std::string::npos);
  const auto seq = dir / "d" / "train" / "human_04_short-s5";
  for (const char* f : {"poses.txt", "times.txt", "calib.txt", "odometry.csv", "truth.csv",
                        "velodyne/000009.bin", "labels/000009.label", "bev/000009.bin"})
    CHECK(std::filesystem::exists(seq / f));
  const models::BevConfig c;
  const auto s = models::load_sequence(seq, c);
  REQUIRE(s.scans.size() == 10);
  size_t on = 0;
  for (auto v : s.targets.back()) on += v;
  CHECK(on >= 4);  // the walking person's footprint: a few 0.2 m cells
  CHECK(on <= 30);
  std::tie(rc, out) =
      test::shell("dataset " + (dir / "recipe.yaml").string() + " --quiet --out " + (dir / "d").string());
  CHECK(out.find("0 sequences written, 2 kept from an earlier run") != std::string::npos);

  // storm train: two epochs straight, or one, a stop, and --resume, give the same network.
  const std::string data = (dir / "d").string(), a = (dir / "a.pt").string(), b = (dir / "b.pt").string();
  std::tie(rc, out) = test::shell("train " + data + " --epochs 2 --threads 1 --quiet --out " + a);
  REQUIRE(rc == 0);
  CHECK(out.find("trained 167121 parameters, 2 epochs") != std::string::npos);
  std::tie(rc, out) =
      test::shell("train " + data + " --epochs 2 --threads 1 --quiet --max-minutes 0.00001 --out " + b);
  REQUIRE(rc == 0);
  CHECK(out.find("1 epochs") != std::string::npos);  // stopped after the first
  std::tie(rc, out) = test::shell("train " + data + " --epochs 2 --threads 1 --quiet --resume --out " + b);
  REQUIRE(rc == 0);
  std::tie(rc, out) = test::shell("train " + data + " --epochs 2 --threads 1 --quiet --resume --stride 2 --out " + b);
  CHECK(rc == 2);  // another network than the checkpoint's: refused, not trained on the wrong input
  CHECK(out.find("resume with the flags it was started with") != std::string::npos);
  auto ma = models::GridNet::load(a + ".ckpt"), mb = models::GridNet::load(b + ".ckpt");
  std::vector<models::Pillars> pil;
  std::vector<Vector3d> vel;
  models::make_sample(c, s.scans, 9, 3, pil, vel);
  const auto batch = models::make_batch(c, {pil}, {vel});
  CHECK(ma.predict(batch) == mb.predict(batch));
  // --init: fine-tuning starts from a trained model's weights. At a learning rate far below a float's
  // step, an epoch from a keeps a's outputs, where the same epoch from random weights does not; a
  // network of other flags is refused before any training.
  const std::string f = (dir / "f.pt").string(), g = (dir / "g.pt").string();
  std::tie(rc, out) = test::shell("train " + data + " --epochs 1 --threads 1 --quiet --lr 1e-12 --init " + a +
                                  " --out " + f);
  REQUIRE(rc == 0);
  std::tie(rc, out) = test::shell("train " + data + " --epochs 1 --threads 1 --quiet --lr 1e-12 --out " + g);
  REQUIRE(rc == 0);
  auto m0 = models::GridNet::load(a), mf = models::GridNet::load(f), mg = models::GridNet::load(g);
  CHECK(mf.card().find("from a.pt") != std::string::npos);
  const auto p0 = m0.predict(batch), pf = mf.predict(batch), pg = mg.predict(batch);
  REQUIRE(p0.size() == 1);
  REQUIRE(pf.size() == 1);
  REQUIRE(pf[0].size() == p0[0].size());
  double kept = 0, random = 0;
  for (size_t k = 0; k < p0[0].size(); ++k) {
    kept = std::max(kept, static_cast<double>(std::abs(pf[0][k] - p0[0][k])));
    random = std::max(random, static_cast<double>(std::abs(pg[0][k] - p0[0][k])));
  }
  INFO("from a: " << kept << ", from random weights: " << random);
  CHECK(random > 0.01);  // two epochs on a tiny dataset moved the outputs this far
  CHECK(kept < random / 100);
  std::tie(rc, out) = test::shell("train " + data + " --epochs 1 --threads 1 --quiet --stride 2 --init " + a +
                                  " --out " + (dir / "h.pt").string());
  CHECK(rc == 2);
  CHECK(out.find("start from a model of the same network") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "h.pt"));
  // The points' lowest z is an input filter, not the network: a fine-tune may leave the floor out
  // (--z-min 0.1), and a fine-tune of that model without --z-min keeps it out.
  const std::string fl = (dir / "fl.pt").string(), fl2 = (dir / "fl2.pt").string();
  REQUIRE(test::shell("train " + data + " --epochs 1 --threads 1 --quiet --lr 1e-12 --z-min 0.1 --init " + a +
                      " --out " + fl).first == 0);
  REQUIRE(test::shell("train " + data + " --epochs 1 --threads 1 --quiet --lr 1e-12 --init " + fl + " --out " + fl2)
              .first == 0);
  CHECK(models::GridNet::load(fl).config().bev.z_min == 0.1);
  CHECK(models::model_config(fl2).bev.z_min == 0.1);
  CHECK(models::GridNet::load(a).config().bev.z_min == -0.5);
  CHECK_THROWS_WITH(mf.set_z_min(3.5), Catch::Contains("must lie a cell or more under z_max"));
  std::tie(rc, out) = test::shell("train " + data + " --init " + (dir / "none.pt").string() + " --out " + f);
  CHECK(rc == 2);
  CHECK(out.find("none.pt: no such model file") != std::string::npos);
  // A seed in two splits would leak a layout from training into evaluation.
  test::write_text(dir / "leak.yaml", "seconds: 1.0\nsplits:\n  train:\n    - {scenario: " + src +
                                          "/scenarios/ci/human_04_short.yaml, seeds: [5]}\n  test:\n"
                                          "    - {scenario: " +
                                          src + "/scenarios/ci/quad_11_short.yaml, seeds: [5]}\n");
  std::tie(rc, out) =
      test::shell("dataset " + (dir / "leak.yaml").string() + " --out " + (dir / "e").string());
  CHECK(rc == 2);
  CHECK(out.find("seed 5 is in both train and test") != std::string::npos);
  // target: visible marks only the cells that hold the walker's returns: near its footprint, fewer.
  test::write_text(dir / "visible.yaml", "seconds: 1.0\ntarget: visible\nsplits:\n  train:\n    - {scenario: " +
                                             src + "/scenarios/ci/human_04_short.yaml, seeds: [5]}\n");
  std::tie(rc, out) =
      test::shell("dataset " + (dir / "visible.yaml").string() + " --quiet --out " + (dir / "v").string());
  REQUIRE(rc == 0);
  CHECK(test::read_file(dir / "v" / "bev.yaml").find("target: visible") != std::string::npos);
  const auto vis = models::load_sequence(dir / "v" / "train" / "human_04_short-s5", c, false);
  CHECK(vis.scans.front().points.empty());  // the points stay on disk
  CHECK(models::read_points(vis, 9).size() == s.scans[9].points.size());
  size_t vis_on = 0, far = 0;
  for (size_t cell = 0; cell < vis.targets.back().size(); ++cell) {
    if (!vis.targets.back()[cell]) continue;
    ++vis_on;
    bool near = false;  // within one cell of a footprint cell
    for (size_t o = 0; o < s.targets.back().size(); ++o)
      near = near || (s.targets.back()[o] &&
                      (models::cell_center(c, {0, 0}, static_cast<int64_t>(cell)) -
                       models::cell_center(c, {0, 0}, static_cast<int64_t>(o)))
                              .cwiseAbs()
                              .maxCoeff() <= 0.21);
    far += !near;
  }
  CHECK(vis_on >= 1);
  CHECK(vis_on <= on + 4);
  CHECK(far == 0);
  test::write_text(dir / "bad.yaml", "target: boxes\nsplits:\n  train: []\n");
  std::tie(rc, out) = test::shell("dataset " + (dir / "bad.yaml").string() + " --out " + (dir / "w").string());
  CHECK(rc == 2);
  CHECK(out.find("target 'boxes': allowed footprint") != std::string::npos);
}
