// The rest of docs/bad-input.md: each row that test_bad_input.cpp (the issues' list) does not hold,
// through the storm command line as a user meets it, asserting the message and the exit code.
// One TEST_CASE per section of the document, in its order.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "bad_input_helpers.hpp"

namespace fs = std::filesystem;
namespace test = storm::test;

using namespace storm::test::bad;

namespace {

const std::string kCi = kSrc + "/scenarios/suites/ci.yaml";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// The file with its line `index` (0-based) replaced by `line`, or dropped when `line` is empty.
void set_line(const fs::path& file, size_t index, const std::string& line) {
  auto lines = lines_of(test::read_file(file));
  REQUIRE(index < lines.size());
  if (line.empty())
    lines.erase(lines.begin() + static_cast<long>(index));
  else
    lines[index] = line;
  test::write_text(file, joined(lines));
}

/// A suite file in a scratch folder; its jobs name scenarios by absolute path.
std::string suite_file(const std::string& name, const std::string& text) {
  const auto dir = test::temp_dir("rows_suite_" + name);
  test::write_text(dir / "suite.yaml", text);
  return (dir / "suite.yaml").string();
}

/// A scenario file in a scratch folder.
std::string scenario_file(const std::string& name, const std::string& text) {
  const auto dir = test::temp_dir("rows_scn_" + name);
  test::write_text(dir / "s.yaml", text);
  return (dir / "s.yaml").string();
}

}  // namespace

TEST_CASE("bad input rows: CLI flags", "[bad-input]") {
  expect("", 2, "usage: storm <verb>");
  expect("run " + kBox + " --seconds abc", 2, "failed to parse");
  expect("run " + kBox + " --seconds 20", 2, "--seconds 20: allowed up to the scenario's duration (10 s)");
  const auto out = test::temp_dir("rows_flags");
  expect("simulate --out " + (out / "a").string(), 2, "name one scenario file, or pass --demo");
  expect("simulate " + kBox + " --demo --out " + (out / "b").string(), 2, "name one scenario file, or pass --demo");
  CHECK_FALSE(fs::exists(out / "a"));
  CHECK_FALSE(fs::exists(out / "b"));
  expect("run " + kBox + " --detector storm-ng,storm-ng", 2, "--detector storm-ng,storm-ng: 'storm-ng' named twice");
  expect("suite " + kCi + " --jobs 0", 2, "--jobs 0: allowed 1 .. 256");
  expect("suite " + kCi + " --jobs 257", 2, "--jobs 257: allowed 1 .. 256");
  expect("suite " + kCi + " --resume", 2, "--resume needs --out (the folder of the interrupted run)");
  expect("scenario nope", 2, "unknown scenario command 'nope': allowed check, show");
  const auto m = (out / "m.pt").string();
  expect("train " + out.string() + " --out " + m + " --epochs 0", 2, "--epochs 0: allowed 1 .. 1000");
  expect("train " + out.string() + " --out " + m + " --epochs 1001", 2, "--epochs 1001: allowed 1 .. 1000");
  expect("train " + out.string() + " --out " + m + " --stride 0", 2, "--stride 0: allowed 1 .. 10 scans");
  expect("train " + out.string() + " --out " + m + " --small-movers -1", 2, "--small-movers -1: allowed 0 (off)");
  expect("train " + out.string() + " --out " + m + " --small-weight 0.5", 2, "--small-weight 0.5: allowed 1 .. 100");
  expect("train " + out.string() + " --out " + m + " --thin-movers 1.5", 2, "--thin-movers 1.5: allowed 0 (off) .. 1");
  expect("train " + out.string() + " --out " + m + " --shift-grid 6", 2, "--shift-grid 6: allowed 0 (off) .. 5 m");
  expect("train " + out.string() + " --out " + m + " --z-min 3", 2, "--z-min 3: allowed -5 .. 2 m (above the floor)");
  expect("bench gridnet --z-min -6", 2, "--z-min -6: allowed -5 .. 2 m (above the floor)");
  expect("bench detector --detector storm --gridnet-cpu 4096", 2, "--gridnet-cpu 4096: allowed -1 (the configuration's)");
  expect("bench detector --gridnet-cpu 0", 2, "--gridnet-cpu 0: only storm has a GridNet thread (--detector storm-ng)");
  CHECK_FALSE(fs::exists(m));
}

TEST_CASE("bad input rows: scenario values that contradict each other or the room", "[bad-input]") {
  expect("run " + scenario_with("rows_burn", "duration: 10.0", "duration: 10.0\nburn_in: 10.0"), 2,
         "s.yaml:5: burn_in = 10: must be shorter than duration (10 s)");
  expect("run " + scenario_with("rows_start", "speed: 1.5,", "speed: 1.5, start: 10.0,"), 2,
         "s.yaml:10: actors[0].start = 10: must be before the end of the scenario (10 s)");
  const std::string room = "name: t\nduration: 5.0\nroom:\n  size: [10.0, 10.0, 3.0]\n";
  const std::string sensor = "sensor:\n  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}\n";
  const std::string quad =
      room + sensor +
      "actors:\n  - kind: quadcopter\n    altitude: [0.5, 2.0]\n"
      "    path: {type: waypoints, points: [[1.0, 1.0, 1.0], [2.0, 2.0, 2.5]]}\n";
  expect("run " + scenario_file("quad", quad), 2,
         "s.yaml:10: actors[0].path.points[1] z = 2.5: outside the altitude range [0.5, 2] m");
  const std::string overlap = room + sensor +
                              "obstacles:\n  fixed:\n    - {kind: pillar, at: [2.0, 2.0]}\n"
                              "    - {kind: pillar, at: [2.1, 2.0]}\n";
  expect("run " + scenario_file("overlap", overlap), 2, "s.yaml:10: obstacles.fixed[1] overlaps obstacles.fixed[0]");
  const std::string ceiling = room + sensor + "obstacles:\n  fixed:\n    - {kind: pillar, at: [2.0, 2.0], height: 3.0}\n";
  expect("run " + scenario_file("ceiling", ceiling), 2,
         "s.yaml:9: obstacles.fixed[0]: height 3 m reaches the ceiling (3 m)");
  expect("run " + scenario_with("rows_sensor_out", "at: [0.0, 0.0, 0.5]", "at: [6.0, 0.0, 0.5]"), 2,
         "s.yaml:8: sensor.mount.at [6, 0, 0.5] is outside the 10 x 10 x 3 m room (allowed: 0.1 m inside the walls)");
  const std::string in_pillar = room + sensor + "obstacles:\n  fixed:\n    - {kind: pillar, at: [0.0, 0.0]}\n";
  expect("run " + scenario_file("in_pillar", in_pillar), 2, "is inside obstacle pillar-0 (a pillar)");
}

TEST_CASE("bad input rows: suite files, and a job whose scenario does not build", "[bad-input]") {
  const std::string head = "name: t\ndetectors: [storm-ng]\nseeds: [1]\njobs:\n  - scenario: " + kBox + "\n";
  expect("suite " + suite_file("dist", head + "    criteria:\n      - {detector: storm-ng, metric: recall, dist: 0.33, min: 0.5}\n"),
         2, "suite.yaml:7: dist = 0.33: allowed 0.05 .. 1.0 m in steps of 0.05 (the scored curve)");
  expect("suite " + suite_file("det", head + "    criteria:\n      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.5}\n"),
         2, "suite.yaml:7: jobs[0].criteria[0].detector = 'dynablox': allowed storm-ng");
  expect("suite " + suite_file("minmax", head + "    criteria:\n      - {detector: storm-ng, metric: recall, dist: 0.5}\n"),
         2, "suite.yaml:7: jobs[0].criteria[0]: give min and/or max");
  expect("suite " + suite_file("key", head + "job: 1\n"), 2,
         "suite.yaml:6: unknown key 'job' in the suite (did you mean 'jobs'?); allowed: name, description, detectors, seeds, jobs");

  // A scenario that parses but does not build (a table outside the room): the job fails with the
  // scenario's file:line, the other job runs and is reported, and the suite exits 2 (bad input), as
  // storm run and storm scenario check do for the same file.
  const auto bad = scenario_file("nobuild", "name: nobuild\nduration: 5.0\nroom:\n  size: [10.0, 10.0, 3.0]\n"
                                            "sensor:\n  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}\n"
                                            "obstacles:\n  fixed:\n    - {kind: table, at: [4.9, 0.0]}\n");
  const auto suite = suite_file("nobuild", head + "  - scenario: " + bad + "\n");
  const auto out = test::temp_dir("rows_nobuild_out");
  const auto [rc, log] = test::shell("suite " + suite + " --seconds 1 --quiet --out " + out.string());
  INFO(log);
  CHECK(rc == 2);
  CHECK_THAT(log, Catch::Contains("s.yaml:9: obstacles.fixed[0]: a table at [4.9, 0] does not fit inside the 10 x 10 m room"));
  CHECK_THAT(log, Catch::Contains("1 of 2 jobs have a scenario that does not build"));
  CHECK(fs::exists(out / "jobs" / "box_crossing-s1" / "results.json"));  // the good job ran
  CHECK_THAT(test::read_file(out / "suite.json"), Catch::Contains("\"bad_input\": true"));
  expect("run " + bad + " --seconds 1", 2, "does not fit inside the 10 x 10 m room");
  expect("scenario check " + suite, 2, "does not fit inside the 10 x 10 m room");
  // storm merge of that folder keeps the verdict; storm sweep of the suite draws no tables.
  expect("merge --out " + (out / "merged").string() + " " + out.string(), 2, "1 of 2 jobs have a scenario that does not build");
  expect("sweep " + suite + " --seconds 1 --quiet", 2, "1 of 2 jobs did not finish: no tables");
}

TEST_CASE("bad input rows: storm merge of folders that are not shards of one run", "[bad-input]") {
  const auto dir = test::temp_dir("rows_merge");
  const std::string one = "name: one\ndetectors: [storm-ng]\nseeds: [1, 2]\njobs:\n  - scenario: " + kBox + "\n";
  const std::string two = "name: two\ndetectors: [storm-ng]\nseeds: [1, 2]\njobs:\n  - scenario: " + kBox + "\n";
  REQUIRE(test::shell("suite " + suite_file("merge1", one) + " --seconds 0.5 --quiet --shard 0/2 --out " + (dir / "a").string()).first == 0);
  REQUIRE(test::shell("suite " + suite_file("merge2", two) + " --seconds 0.5 --quiet --shard 1/2 --out " + (dir / "b").string()).first == 0);
  expect(fmt::format("merge --out {} {} {}", (dir / "m").string(), (dir / "a").string(), (dir / "b").string()), 2,
         "not shards of one run");
  fs::create_directories(dir / "empty");
  expect(fmt::format("merge --out {} {} {}", (dir / "m").string(), (dir / "a").string(), (dir / "empty").string()), 2,
         "empty/suite.json: cannot read the file (expected a storm suite output folder)");
  CHECK_FALSE(fs::exists(dir / "m" / "suite.json"));
}

TEST_CASE("bad input rows: a detector configuration file that is missing or not YAML", "[bad-input]") {
  const auto dir = test::temp_dir("rows_cfg");
  expect("run " + kBox + " --detector-config " + (dir / "none.yaml").string(), 2, "none.yaml: cannot read the file");
  test::write_text(dir / "bad.yaml", "storm-ng:\n  mos: [1, 2\n");
  expect("run " + kBox + " --detector-config " + (dir / "bad.yaml").string(), 2, "YAML syntax error");
  expect("run " + kBox + " --detector-config " + (dir / "bad.yaml").string(), 2, "bad.yaml:");
}

TEST_CASE("bad input rows: KITTI-layout recordings", "[bad-input]") {
  const auto rec = recording("rows_kitti");
  const std::string r = rec.string();
  const auto times = test::read_file(rec / "times.txt"), poses = test::read_file(rec / "poses.txt");
  const auto restore = [&] {
    test::write_text(rec / "times.txt", times);
    test::write_text(rec / "poses.txt", poses);
  };
  set_line(rec / "times.txt", 2, "0.3s");
  expect("replay " + r, 2, "times.txt:3: stamp = '0.3s': expected a number");
  set_line(rec / "times.txt", 2, "inf");
  expect("replay " + r, 2, ": scan 2 has a non-finite stamp");
  restore();
  fs::remove(rec / "times.txt");
  expect("replay " + r, 2, "times.txt: cannot read the file");
  restore();
  set_line(rec / "poses.txt", 1, "1 0 0 0 0 1 0 0 0 0 1");
  expect("replay " + r, 2, "poses.txt:2: 11 numbers, a KITTI pose has 12 (3 x 4, row-major)");
  set_line(rec / "poses.txt", 1, "2 0 0 0 0 1 0 0 0 0 1 0");
  expect("replay " + r, 2, "poses.txt:2: the rotation is not orthonormal");
  set_line(rec / "poses.txt", 1, "-1 0 0 0 0 1 0 0 0 0 1 0");  // a reflection, not a rotation
  expect("replay " + r, 2, "poses.txt:2: the rotation is not orthonormal");
  restore();
  const auto odometry = test::read_file(rec / "odometry.csv");
  set_line(rec / "odometry.csv", 5, "");
  expect("replay " + r, 2, "odometry.csv: 4 rows for 5 scans");
  test::write_text(rec / "odometry.csv", odometry);
  const auto bin = rec / "velodyne" / "000003.bin";
  const auto points = test::read_file(bin);
  test::write_text(bin, points + "abc");
  expect("replay " + r + " --burn-in 0", 2,
         fmt::format("000003.bin: {} bytes, not a whole number of 16-byte points (float32 x y z i)", points.size() + 3));
  test::write_text(bin, points);
  const auto truth = test::read_file(rec / "truth.csv");
  auto rows = lines_of(truth);
  REQUIRE(rows.size() > 1);
  const auto with_field = [&](size_t field, const std::string& value) {
    auto cells = rows;
    std::vector<std::string> f;
    std::istringstream in(cells[1]);
    for (std::string c; std::getline(in, c, ',');) f.push_back(c);
    REQUIRE(field < f.size());
    f[field] = value;
    std::string line;
    for (size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + f[i];
    cells[1] = line;
    test::write_text(rec / "truth.csv", joined(cells));
  };
  with_field(0, "99");
  expect("replay " + r, 2, "truth.csv:2: frame = 99: allowed 0 .. 4 (the recording's scans)");
  with_field(5, "nan");  // cx
  expect("replay " + r, 2, "truth.csv:2: cx = 'nan': expected a number");
  with_field(5, "inf");
  expect("replay " + r, 2, "truth.csv:2: the centre is not finite");
  test::write_text(rec / "truth.csv", truth);
  // storm score: recorded detections need the recording's truth, and a recording has no seed.
  const auto csv = rec.parent_path() / "none.csv";
  test::write_text(csv, "stamp,id,x,y,z\n");
  expect("score " + r + " --detections " + csv.string() + " --name none --seed 3", 2,
         "--seed and --seconds are for scenario files");
  fs::remove(rec / "truth.csv");
  expect("score " + r + " --detections " + csv.string() + " --name none", 2,
         ": no ground truth (truth.csv, or a storm_sil/Truth topic): nothing to score the detections against");
  fs::remove_all(rec / "velodyne");
  expect("replay " + r, 2, ": no velodyne/ folder and no .pcd files: not a recording");
}

TEST_CASE("bad input rows: PCD recordings and their poses CSV", "[bad-input]") {
  const auto rec = recording("rows_pcd", "pcd");
  const std::string r = rec.string() + " --burn-in 0";
  const auto odometry = test::read_file(rec / "odometry.csv");
  fs::remove(rec / "odometry.csv");
  expect("replay " + r, 2, ": 5 PCD files but no odometry.csv or poses.csv (columns stamp,x,y,z,qw,qx,qy,qz)");
  // A ragged end (issue 36): the last file recorded after the last pose is skipped, with a warning;
  // more poses than files is an error.
  test::write_text(rec / "odometry.csv", odometry.substr(0, odometry.rfind('\n', odometry.size() - 2) + 1));
  expect("replay " + r, 0, "warning: " + rec.string() + ": 1 of 5 scans skipped, recorded after the last pose (4 rows "
                           "in odometry.csv): the first 000004.pcd, the last 000004.pcd");
  test::write_text(rec / "odometry.csv", odometry + odometry.substr(odometry.rfind('\n', odometry.size() - 2) + 1));
  expect("replay " + r, 2, "odometry.csv: 6 poses for 5 PCD files: they must agree (or the last files lack their pose)");
  const auto spoil = [&](size_t index, const std::string& line) {  // one line of the original
    test::write_text(rec / "odometry.csv", odometry);
    set_line(rec / "odometry.csv", index, line);
  };
  spoil(0, "frame,stamp,x,y,z,qw,qx,qy,q,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body");
  expect("replay " + r, 2, "odometry.csv:1: no column 'qz' (the header has: frame,stamp,x,y,z,qw,qx,qy,q,vx_body");
  spoil(2, "1,0.2,0,0");
  expect("replay " + r, 2, "odometry.csv:3: 4 values, the header has 15 columns");
  spoil(2, "1,0.2,0,0,0.5,2,0,0,0,0,0,0,0,0,0");
  expect("replay " + r, 2, "odometry.csv:3: quaternion (2, 0, 0, 0) is not of unit length");
  test::write_text(rec / "odometry.csv", odometry);
  const auto pcd = rec / "000001.pcd";
  const auto p = test::read_file(pcd);
  const auto replaced = [&](const std::string& from, const std::string& to) {
    REQUIRE(p.find(from) != std::string::npos);
    test::write_text(pcd, std::string(p).replace(p.find(from), from.size(), to));
  };
  replaced("DATA binary", "DATA lzma");
  expect("replay " + r, 2, "000001.pcd:11: DATA lzma: allowed ascii, binary, binary_compressed");
  replaced("FIELDS", "FIELDZ");
  expect("replay " + r, 2, "000001.pcd: not a PCD file (needs FIELDS, SIZE, TYPE and DATA lines)");
  replaced("TYPE F", "TYPE U");
  expect("replay " + r, 2, "000001.pcd: field x must be float32 (TYPE F, SIZE 4)");
  // An ASCII PCD reads (exit 0); a NaN in it is not a number to the ASCII reader (exit 2).
  const std::string ascii =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity t label\nSIZE 4 4 4 4 4 4\nTYPE F F F F F U\n"
      "COUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n";
  test::write_text(pcd, ascii + "1 2 0.5 10 0 0\n2 1 0.5 10 0.001 0\n");
  expect("replay " + r + " --quiet", 0, "5 scans");
  test::write_text(pcd, ascii + "1 2 0.5 10 0 0\n2 nan 0.5 10 0.001 0\n");
  expect("replay " + r, 2, "000001.pcd:13: expected 6 numbers");
}

TEST_CASE("bad input rows: recorded detections: names, tolerance, stamps of no frame", "[bad-input]") {
  const auto dir = test::temp_dir("rows_dets");
  const auto csv = (dir / "d.csv").string();
  test::write_text(csv, "stamp,id,x,y,z\n");
  const std::string score = "score " + kBox + " --seconds 1 --burn-in 0 --quiet --detections " + csv;
  expect(score + " --name ''", 2, "--name '': a name, not empty and not exec:...");
  expect(score + " --name exec:x", 2, "--name 'exec:x': a name, not empty and not exec:...");
  expect(score + " --name a --detections " + csv + " --name a", 2, "--name a given twice");
  expect(score + " --name storm-ng --detector storm-ng", 2,
         "--name storm-ng: also a --detector; give the recorded detections another name");
  expect(score + " --name a --stamp-tolerance 0.05", 2, "--stamp-tolerance 0.05: allowed 0 <= s < 0.05 (half a scan)");
  expect(score + " --name a --stamp-tolerance -1", 2, "--stamp-tolerance -1: allowed 0 <= s < 0.05 (half a scan)");
  // Frames are at 0.1 s steps: a detection at 0.35 s is of no frame; the run goes on (exit 0).
  test::write_text(csv, "stamp,id,x,y,z\n0.35,1,0,0,1\n");
  expect(score + " --name a", 0, "1 of 1 detections have a stamp within 0.001 s of no frame's stamp");
}

TEST_CASE("bad input rows: training recipes, and a damaged checkpoint", "[bad-input]") {
  const auto dir = test::temp_dir("rows_recipe");
  test::write_text(dir / "r.yaml", "name: r\nsplits:\n  train:\n    - {scenario: nope.yaml, seeds: [1]}\n");
  expect("dataset " + (dir / "r.yaml").string() + " --out " + (dir / "d").string(), 2,
         "r.yaml:4: splits.train[0].scenario: no such file (" + (dir / "nope.yaml").string() + ")");
  test::write_text(dir / "r.yaml", "name: r\nsplit: {}\n");
  expect("dataset " + (dir / "r.yaml").string() + " --out " + (dir / "d").string(), 2,
         "r.yaml:2: unknown key 'split' in the recipe (did you mean 'splits'?); allowed: name, description, seconds, target, splits");
  CHECK_FALSE(fs::exists(dir / "d"));
  // storm train --resume with a cut checkpoint (a disk that filled up): named, before any epoch.
  test::write_text(dir / "r.yaml", "name: r\nseconds: 0.5\nsplits:\n  train:\n    - {scenario: " + kBox + ", seeds: [1]}\n");
  REQUIRE(test::shell("dataset " + (dir / "r.yaml").string() + " --out " + (dir / "d").string()).first == 0);
  const std::string model = test::read_file(kSrc + "/models/gridnet.pt");
  test::write_text(dir / "m.pt.ckpt", model.substr(0, model.size() / 2));
  expect("train " + (dir / "d").string() + " --out " + (dir / "m.pt").string() + " --resume --epochs 1", 2,
         "m.pt.ckpt: not a GridNet model file (truncated or another format)");
  CHECK_FALSE(fs::exists(dir / "m.pt"));
}

TEST_CASE("bad input rows: output folders that cannot be made", "[bad-input]") {
  const auto dir = test::temp_dir("rows_out");
  test::write_text(dir / "file", "x");
  const auto under_file = (dir / "file" / "sub").string();
  expect("run " + kBox + " --seconds 0.5 --burn-in 0 --quiet --out " + under_file, 2, "cannot create folder '" + under_file);
  expect("demo --seconds 0.5 --burn-in 0 --quiet --out " + under_file, 2, "cannot create folder '" + under_file);
  expect("dataset " + kSrc + "/models/recipe.yaml --out " + under_file, 2, "cannot create folder '" + under_file);
  REQUIRE(test::shell("run " + kBox + " --seconds 0.5 --burn-in 0 --quiet --out " + (dir / "res").string()).first == 0);
  expect("report " + (dir / "res").string() + " --out " + under_file, 2, "cannot create folder '" + under_file);
  expect("view " + kBox + " --seconds 0.5 --out " + under_file, 2, "cannot create folder '" + under_file);
  expect("scenario show " + kBox + " --png " + under_file + "/top.png", 2, "cannot write '" + under_file + "/top.png'");
  const std::string one = "name: one\ndetectors: [storm-ng]\nseeds: [1]\njobs:\n  - scenario: " + kBox + "\n";
  REQUIRE(test::shell("suite " + suite_file("out1", one) + " --seconds 0.5 --quiet --out " + (dir / "suite").string()).first == 0);
  expect("merge --out " + under_file + " " + (dir / "suite").string(), 2, "cannot create folder '" + under_file);
  fs::create_directories(dir / "ds" / "train");  // the dataset is checked first
  expect("train " + (dir / "ds").string() + " --out " + under_file + "/m.pt", 2, "cannot create folder '" + under_file);
  expect("dataset " + kSrc + "/models/recipe.yaml --out " + (dir / "file").string(), 2,
         "cannot create folder '" + (dir / "file").string() + "': Not a directory");
  CHECK(test::read_file(dir / "file") == "x");
  if (::geteuid() != 0) {  // root writes anywhere: the permission case only means something for users
    fs::create_directories(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    expect("dataset " + kSrc + "/models/recipe.yaml --out " + (dir / "ro").string(), 2,
           "folder '" + (dir / "ro").string() + "' is not writable");
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
}

TEST_CASE("bad input rows: exec: detectors without a program, or one not in PATH", "[bad-input]") {
  expect("run " + kBox + " --seconds 0.5 --burn-in 0 --detector exec:", 2, "--detector exec:: no program after 'exec:'");
  expect("run " + kBox + " --seconds 0.5 --burn-in 0 --detector exec:storm-no-such-program", 1,
         "cannot start 'storm-no-such-program'");
}
