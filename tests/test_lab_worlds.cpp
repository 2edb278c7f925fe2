// The lab's worlds (scenarios/README.md, "The worlds"): nested obstacle rooms, actors that roam
// the whole run, the markers motion capture tracks; and the fidelity against the paper's tables.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "reports/fidelity.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/simulator.hpp"
#include "sim_helpers.hpp"

using namespace storm;

namespace {
scenarios::ScenarioSpec parse(const std::string& yaml) { return scenarios::parse_scenario(yaml, "test.yaml"); }

std::string lab_room(int count, int seed) {
  return fmt::format(
      "name: lab\nseed: {}\nobstacles:\n  random: {{count: {}, layout: lab, group: 0.5, surround: 1.0, min_gap: 0.5, "
      "keep_clear: 0.8}}\n",
      seed, count);
}
}  // namespace

TEST_CASE("lab layout: a room of n obstacles is the room of fewer with more added, gaps are touching or "
          "passable, the sensor kept clear",
          "[scenarios][lab]") {
  for (const int seed : {1, 2, 3}) {
    const auto big = scenarios::place_obstacles(parse(lab_room(31, seed)));
    REQUIRE(big.size() == 31);
    size_t touching = 0;
    for (size_t i = 0; i < big.size(); ++i) {
      INFO("seed " << seed << " obstacle " << i);
      CHECK(sim::inside_room(big[i].footprint, 10, 10, 0.05));
      CHECK(sim::distance(big[i].footprint, sim::Vec2(0, 0)) >= 0.8);
      for (size_t j = 0; j < i; ++j) {
        const double gap = sim::distance(big[i].footprint, big[j].footprint);
        CHECK(gap > 0.0);
        CHECK((gap <= 0.06 + 1e-9 || gap >= 0.5 - 1e-9));
        touching += gap <= 0.06 + 1e-9;
      }
    }
    CHECK(touching >= 5);  // a share of them stands against another
    for (const int n : {4, 16}) {  // the lab added obstacles between experiments: rooms nest
      const auto small = scenarios::place_obstacles(parse(lab_room(n, seed)));
      REQUIRE(small.size() == static_cast<size_t>(n));
      for (size_t i = 0; i < small.size(); ++i) {
        CHECK((small[i].footprint.center - big[i].footprint.center).norm() == 0.0);
        CHECK(small[i].kind == big[i].kind);
      }
    }
  }
}

TEST_CASE("roam: people and quadcopters move until the end of the run, the quadcopter inside its band",
          "[scenarios][roam]") {
  const auto built = scenarios::build_scenario(
      parse("name: roam\nseed: 5\nduration: 60\nobstacles:\n  random: {count: 11, layout: lab}\nactors:\n"
            "  - {kind: human, speed: 1.3, path: {type: roam}}\n"
            "  - {kind: quadcopter, max_speed: 4.0, altitude: [1.0, 2.2], wall_margin: 0.2, path: {type: roam}}\n"));
  REQUIRE(built.world.bodies().size() == 2);
  for (uint32_t id = 1; id <= 2; ++id) {
    const sim::Body& body = built.world.body(id);
    const auto& tr = *body.parts[0].trajectory;
    double moved_late = 0;  // metres covered in the last 5 s
    for (double t = 55.0; t < 59.9; t += 0.1) moved_late += (tr.pose(t + 0.1).translation() - tr.pose(t).translation()).norm();
    INFO(body.name << " moved " << moved_late << " m in the last 5 s");
    CHECK(moved_late > (body.kind == "human" ? 3.0 : 5.0));
    if (body.kind != "quadcopter") continue;
    for (double t = 0; t <= 60.0; t += 0.05) {
      const sim::Vec3 p = tr.pose(t).translation();
      INFO("t = " << t << ": " << p.transpose());
      REQUIRE(p.z() >= 1.0 - 0.1);
      REQUIRE(p.z() <= 2.2 + 0.1);
      REQUIRE(std::abs(p.x()) <= 5.0 - 0.3 - 0.2 + 1e-6);  // rotor radius and wall margin
      REQUIRE(std::abs(p.y()) <= 5.0 - 0.3 - 0.2 + 1e-6);
    }
  }
  CHECK_THROWS_WITH(parse("name: b\nactors:\n  - {kind: box, path: {type: roam}}\n"),
                    Catch::Contains("test.yaml:3: actors[0].path.type = 'roam': for people and quadcopters"));
  CHECK_THROWS_WITH(parse("name: b\nactors:\n  - {kind: human, path: {type: roam, goals: 5}}\n"),
                    Catch::Contains("unknown key 'goals'"));
  CHECK_THROWS_WITH(parse("name: b\nobstacles:\n  random: {count: 3, layout: tidy}\n"),
                    Catch::Contains("obstacles.random.layout = 'tidy'") && Catch::Contains("corridors, lab"));
  CHECK_THROWS_WITH(parse("name: b\nobstacles:\n  random: {count: 3, group: 1.5}\n"),
                    Catch::Contains("obstacles.random.group = 1.5"));
}

TEST_CASE("markers: a person's at the crown of the head, a quadcopter's at its body centre, velocities "
          "from the trajectory",
          "[scenarios][truth]") {
  auto built = scenarios::build_scenario(
      parse("name: m\nseed: 3\nduration: 8\nactors:\n"
            "  - {kind: human, height: 1.80, speed: 1.2, path: {type: waypoints, points: [[-4, 2], [4, 2]]}}\n"
            "  - {kind: quadcopter, max_speed: 2.0, path: {type: waypoints, points: [[-3, -2, 1.5], [3, -2, 1.5]]}}\n"));
  sim::Simulator sim(built.world, built.rig, test::noiseless());
  for (uint64_t k = 20; k < 50; k += 5) {
    const sim::Scan s = sim.scan(k);
    REQUIRE(s.truth.size() == 2);
    for (const auto& t : s.truth) {
      INFO(t.kind << " at frame " << k);
      if (t.kind == "human") {
        CHECK(std::abs(t.reference.z() - 0.99 * 1.80) < 0.03);   // the crown, bobbing 1.5 cm
        CHECK((t.reference - t.center).head<2>().norm() < 0.15);  // above the body, not off it
        CHECK(std::abs(t.velocity.head<2>().norm() - 1.2) < 0.05);
        CHECK(std::abs(t.reference.z() - t.box.max.z()) < 0.03);
      } else {
        const sim::Vec3 body = built.world.body(t.id).parts[0].trajectory->pose(s.stamp).translation();
        CHECK((t.reference - body).norm() < 1e-9);
        CHECK(t.velocity.norm() <= 2.0 * 1.05);
      }
    }
  }
}

TEST_CASE("fidelity: the paper's tables as data, rows matched by kind and clutter, the bounds", "[fidelity]") {
  const auto cells = reports::read_paper_tables(reports::paper_tables_file());
  CHECK(cells.size() == 72);  // Table I: 5 methods x 3 levels x 3 thresholds; Table II: 3 x 3 x 3
  const auto it = std::find_if(cells.begin(), cells.end(), [](const reports::PaperCell& c) {
    return c.table == "I" && c.obstacles == 16 && c.method == "dynablox" && std::abs(c.dist - 0.5) < 1e-9;
  });
  REQUIRE(it != cells.end());
  CHECK(it->recall == 0.60);
  CHECK(it->precision == 1.00);
  CHECK(it->line == 158);
  // Three levels of ours: people among 16 obstacles at the paper's 0.60, a quadcopter among 0 at
  // 0.54 (paper 0.42), people among 21 (no paper row).
  reports::ReportData d;
  d.methods = {"dynablox"};
  const auto level = [](const std::string& actors, int obstacles, size_t tp, size_t fn) {
    reports::LevelResult l;
    l.actors = actors;
    l.obstacles = obstacles;
    l.scenario = actors + std::to_string(obstacles);
    for (auto& c : l.counts["dynablox"]) c.tp = tp, c.fn = fn, c.hits = tp;
    return l;
  };
  d.levels = {level("human", 16, 60, 40), level("quadcopter", 0, 54, 46), level("human", 21, 5, 5)};
  const auto f = reports::compute_fidelity(d, cells);
  REQUIRE(f.rows.size() == 3);
  CHECK(f.rows[0].paper.at("dynablox")[1]->recall == 0.60);
  CHECK(f.rows[2].paper.empty());  // 21 obstacles: not in the paper
  CHECK(f.merit.at("dynablox").second == 2);
  CHECK(f.merit.at("dynablox").first == Approx((0.0 + 0.12) / 2));
  const auto c = reports::check_bounds(f, {});
  CHECK(c.rows == 2);
  CHECK_FALSE(c.rows_ok);  // 0.12 off on the quadcopter row
  CHECK_FALSE(c.mean_ok);  // 0.06 > 0.05
  CHECK(c.precision_ok);
  reports::FidelityBounds loose;
  loose.row = 0.15;
  loose.mean = 0.07;
  CHECK(reports::check_bounds(f, loose).pass());
  CHECK(reports::paper_method("dynablox-original") == "dynablox");
  CHECK(reports::paper_method("exec:./mine").empty());
}

TEST_CASE("fidelity: fitted and predicted methods, each fit's bounds, the seed-to-seed spread", "[fidelity]") {
  auto cells = reports::read_paper_tables(reports::paper_tables_file());
  CHECK(std::string(reports::fit_role("dynablox")) == "fitted");
  CHECK(std::string(reports::fit_role("lvdot-lidar")) == "fitted");  // beside the paper's LV-DOT NC
  CHECK(std::string(reports::fit_role("storm-ng")) == "fitted");
  CHECK(std::string(reports::fit_role("storm")) == "predicted");
  CHECK(std::string(reports::fit_role("lvdot")) == "predicted");
  CHECK(std::string(reports::fit_role("exec:./mine")).empty());
  // lvdot-nc among 16 obstacles: two seeds at 0.02 and 0.12 (0.07 summed; the paper 0.05, its
  // precision 0.95); the quadcopter's room has no LV-DOT row in the paper.
  reports::ReportData d;
  d.methods = {"lvdot-nc"};
  reports::LevelResult l;
  l.actors = "human";
  l.obstacles = 16;
  harness::Counts a, b;
  a.tp = a.hits = 2, a.fn = 98, a.fp = 1;
  b.tp = b.hits = 12, b.fn = 88, b.fp = 2;
  l.per_input["lvdot-nc"] = {a, b};
  for (auto& c : l.counts["lvdot-nc"]) c = a, c += b;
  reports::LevelResult q = l;
  q.actors = "quadcopter";
  q.obstacles = 0;
  d.levels = {l, q};
  const auto f = reports::compute_fidelity(d, std::move(cells));
  REQUIRE(f.rows.size() == 2);
  CHECK(f.rows[0].spread.at("lvdot-nc").first == Approx(0.02));
  CHECK(f.rows[0].spread.at("lvdot-nc").second == Approx(0.12));
  CHECK(f.rows[1].paper.count("lvdot-nc") == 0);
  const auto bounds = reports::calibration_bounds();
  REQUIRE(bounds.size() == 4);
  CHECK(bounds[3].method == "storm");  // the prediction's test: reported, never a gate
  CHECK_FALSE(bounds[3].gate);
  const reports::FidelityBounds& lv = bounds[1];
  CHECK(lv.method == "lvdot-nc");
  const auto c = reports::check_bounds(f, lv);
  CHECK(c.rows == 1);                  // people only
  CHECK(c.mean == Approx(0.02));       // 0.07 against 0.05
  CHECK(c.rows_ok);
  CHECK_FALSE(c.precision_ok);         // 14 / 17 = 0.82, not within 0.10 of 0.95
  CHECK(c.pass());                     // reported, not a gate
  CHECK(reports::bounds_pass(f, bounds));  // dynablox and storm-ng have no rows here
  reports::FidelityBounds gate = lv;
  gate.precision_required = true;
  CHECK_FALSE(reports::bounds_pass(f, {gate}));
  // A prediction's failed test is reported and does not decide: lv's bound passes beside it.
  reports::FidelityBounds prediction = gate;
  prediction.gate = false;
  CHECK(reports::bounds_pass(f, {lv, prediction}));
  CHECK_FALSE(reports::bounds_pass(f, {prediction}));  // no gating bound checked: no verdict of pass
  CHECK(reports::bounds_verdict(f, prediction).find("Prediction, not fitted and not a gate") == 0);
  const std::string md = reports::fidelity_markdown(f, bounds);
  CHECK(md.find("lvdot-nc (fitted)") != std::string::npos);
  CHECK(md.find("0.02-0.12") != std::string::npos);
  const auto j = reports::fidelity_json(f, bounds);
  CHECK(j["rows"][0]["methods"]["lvdot-nc"]["role"] == "fitted");
  CHECK(j["bounds"].size() == 1);
  CHECK(j["pass"] == true);
}

TEST_CASE("bad input: the scoring flag and key, a seed the original was not run on", "[fidelity][errors]") {
  auto [rc, out] = test::shell("demo --seconds 3 --scoring 3d --quiet");
  CHECK(rc == 2);
  CHECK(out.find("--scoring scoring '3d': allowed paper, strict") != std::string::npos);
  CHECK_THROWS_WITH(
      scenarios::parse_suite("name: s\njobs:\n  - scenario: ../ci/box_crossing.yaml\n    criteria:\n"
                             "      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.5, scoring: strictest}\n",
                             std::string(STORM_SOURCE_DIR) + "/scenarios/suites/x.yaml"),
      Catch::Contains("x.yaml:5: jobs[0].criteria[0].scoring = 'strictest'") && Catch::Contains("paper, strict"));
  std::tie(rc, out) = test::shell("fidelity --reference --seeds 4 --seconds 3 --quiet --out " +
                                  test::temp_dir("fidelity-seed4").string());
  CHECK(rc == 2);
  CHECK(out.find("humans_04-s4.csv: no recorded detections of the original for job humans_04-s4") != std::string::npos);
  std::tie(rc, out) = test::shell("bench detector --detector yolo --scans 1");
  CHECK(rc == 2);
  CHECK(out.find("--detector detector 'yolo': allowed storm, storm-ng, dynablox, lvdot-nc") != std::string::npos);
}

TEST_CASE("storm fidelity --detector-config: the table says whose settings its rows measure", "[fidelity]") {
  const auto dir = test::temp_dir("fidelity-config");
  const auto config = dir / "sensitive.yaml";
  test::write_text(config, "storm-ng:\n  cluster:\n    min_points: 3\n");
  const auto [rc, out] = test::shell(fmt::format(
      "fidelity --detector storm-ng --detector-config {} --seeds 1 --seconds 3 --jobs 2 --quiet --out {}",
      config.string(), (dir / "with").string()));
  INFO(out);
  CHECK((rc == 0 || rc == 1));  // 1 s scored per job: the bounds may fail, nothing else may
  const std::string note = "Detector settings from " + config.string() + " (--detector-config), not the shipped defaults";
  CHECK(out.find(note) < out.find("row "));  // above the table
  CHECK(test::read_file(dir / "with" / "fidelity.md").find(note) != std::string::npos);
  CHECK(test::read_file(dir / "with" / "fidelity.json").find("\"detector_config\": \"" + config.string() + "\"") !=
        std::string::npos);
  const auto [rc2, out2] = test::shell(fmt::format("fidelity --detector storm-ng --seeds 1 --seconds 3 --jobs 2 --quiet --out {}",
                                                   (dir / "without").string()));
  INFO(out2);
  CHECK((rc2 == 0 || rc2 == 1));
  CHECK(out2.find("Detector settings from") == std::string::npos);
  CHECK(test::read_file(dir / "without" / "fidelity.json").find("detector_config") == std::string::npos);
}

TEST_CASE("storm fidelity --reference: our dynablox gives the original's detections on its worlds",
          "[fidelity][dynablox]") {
  const auto dir = test::temp_dir("fidelity-reference");
  const auto [rc, out] =
      test::shell(fmt::format("fidelity --reference --seeds 1 --seconds 8 --jobs 2 --quiet --out {}", dir.string()));
  INFO(out);
  CHECK(rc == 0);
  CHECK(out.find("Bounds: every job within them") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "reference.md"));
  CHECK(std::filesystem::exists(dir / "fidelity.json"));
}

TEST_CASE("storm fidelity --reference --original lvdot: our LV-DOT's LiDAR path gives the original's detections",
          "[fidelity][lvdot]") {
  // The original LV-DOT's recorded detections (scenarios/reference/19269b7/lvdot-original/): ours
  // reproduces them to the bit (the same thinning sequence, the same stages), so every frame of
  // every job agrees to 1 cm, far inside the bounds (P and R within 0.05, 90 % of the
  // frames within 0.1 m).
  const auto dir = test::temp_dir("fidelity-lvdot");
  const auto [rc, out] = test::shell(
      fmt::format("fidelity --reference --original lvdot --seeds 1 --seconds 20 --jobs 2 --quiet --out {}", dir.string()));
  INFO(out);
  CHECK(rc == 0);
  CHECK(out.find("Bounds: every job within them") != std::string::npos);
  size_t rows = 0, identical = 0;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("humans_", 0) != 0 && line.rfind("quad_", 0) != 0) continue;
    ++rows;
    identical += line.find("+0.00/+0.00/+0.000      100.0 %      100.0 %") != std::string::npos;
  }
  CHECK(rows == 14);  // 7 jobs, both scorings
  CHECK(identical == rows);
  CHECK(std::filesystem::exists(dir / "reference.md"));
  // Bad flags name what is allowed.
  auto [rc2, out2] = test::shell("fidelity --reference --original yolo --seeds 1 --seconds 1 --quiet --out " +
                                 test::temp_dir("fidelity-bad").string());
  CHECK(rc2 == 2);
  CHECK(out2.find("--original 'yolo': allowed dynablox, lvdot") != std::string::npos);
  std::tie(rc2, out2) = test::shell("fidelity --original lvdot --seeds 1 --seconds 1 --quiet");
  CHECK(rc2 == 2);
  CHECK(out2.find("--original: only with --reference") != std::string::npos);
}
