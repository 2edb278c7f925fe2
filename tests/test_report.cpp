// Reports (storm report) and bird's-eye views (storm view): every file written, the tables'
// numbers equal results.json's, the video has the frames and size asked for, bad input is exit 2.
#include <catch2/catch.hpp>

#include <opencv2/videoio.hpp>

#include <fstream>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reports/report.hpp"
#include "harness/results.hpp"
#include "harness/run.hpp"
#include "common/sha256.hpp"
#include "harness/source.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::harness;
using namespace storm::reports;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = STORM_SOURCE_DIR;

/// Two small jobs written as results folders: a box and a person, three detectors.
fs::path small_results() {
  static const fs::path dir = [] {
    const auto d = test::temp_dir("report_inputs");
    for (const auto& [name, seconds] : {std::pair{"box_crossing", 4.0}, std::pair{"human_04_short", 4.0}}) {
      SourceInfo info;
      auto src = simulated_source(kSrc + "/scenarios/ci/" + name + ".yaml", std::nullopt, seconds, info);
      write_results(d / name, run_job(*src, info, detector_specs("storm-ng,dynablox,lvdot-nc")));
    }
    return d;
  }();
  return dir;
}

std::string strip_marks(std::string s) {
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == '*' || c == '_'; }), s.end());
  return s;
}

}  // namespace

TEST_CASE("SHA-256 gives the FIPS 180-4 test vectors", "[report]") {
  CHECK(common::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(common::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(common::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(common::sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const auto dir = test::temp_dir("sha");
  test::write_text(dir / "f", "abc");
  CHECK(common::sha256_file(dir / "f") == common::sha256_hex("abc"));
  CHECK_THROWS_AS(common::sha256_file(dir / "none"), common::ReadError);
}

TEST_CASE("tables mark the best and second best per column, position error lower is better", "[report]") {
  Metrics a, b, c;
  a.precision = 0.90, a.recall = 0.80, a.f1 = 0.85, a.pos_err = 0.10, a.tp = 5;
  b.precision = 0.904, b.recall = 0.70, b.f1 = 0.75, b.pos_err = 0.20, b.tp = 5;  // ties a at 2 decimals
  c.precision = 0.50, c.recall = 0.60, c.f1 = 0.55, c.pos_err = 0.0, c.tp = 0;     // no TP: no position error
  const auto t = rank_table({{a, a, a}, {b, b, b}, {c, c, c}});
  CHECK(t[0][0].rank == 1);
  CHECK(t[1][0].rank == 1);  // tie shown as 0.90 = 0.90
  CHECK(t[2][0].rank == 2);
  CHECK(t[0][1].rank == 1);
  CHECK(t[1][1].rank == 2);
  CHECK(t[2][1].rank == 0);
  CHECK(t[0][3].rank == 1);  // 0.10 m beats 0.20 m
  CHECK(t[1][3].rank == 2);
  CHECK_FALSE(t[2][3].valid);
  CHECK(t[2][3].rank == 0);
}

TEST_CASE("storm report writes every file and its tables equal results.json", "[report]") {
  const auto in = small_results();
  const auto out = test::temp_dir("report_out");
  const auto [rc, log] = test::shell(fmt::format("report {} --out {} --title 'Test report'", in.string(), out.string()));
  INFO(log);
  REQUIRE(rc == 0);
  for (const char* f : {"README.md", "index.html", "report.json", "curves.png", "breakdown_visibility.png",
                        "breakdown_proximity.png", "breakdown_speed.png", "breakdown_kind.png",
                        "breakdown_sensor_speed.png"}) {
    INFO(f);
    CHECK(fs::file_size(out / f) > 100);
  }
  const std::string md = test::read_file(out / "README.md");
  const std::string html = test::read_file(out / "index.html");
  CHECK(md.rfind("# Test report\n", 0) == 0);
  // Every level's row of every detector: the 12 numbers are results.json's, rounded.
  size_t rows = 0;
  for (const char* job : {"box_crossing", "human_04_short"}) {
    const auto j = nlohmann::json::parse(test::read_file(in / job / "results.json"));
    const std::string file = j["source"]["file"];
    const size_t at = md.find("`" + file + "`");
    REQUIRE(at != std::string::npos);
    for (const auto& d : j["detectors"]) {
      std::string expected = "| " + d["name"].get<std::string>() + " |";
      for (const char* dist : {"0.75", "0.50", "0.25"})
        for (const char* m : {"precision", "recall", "f1", "pos_err"})
          expected += fmt::format(" {:.2f} |", d["metrics"][dist][m].get<double>());
      const size_t row = md.find("\n| " + d["name"].get<std::string>() + " |", at);
      REQUIRE(row != std::string::npos);
      CHECK(strip_marks(md.substr(row + 1, md.find('\n', row + 1) - row - 1)) == expected);
      ++rows;
    }
  }
  CHECK(rows == 6);
  // The HTML has the same cells, and its images are beside it.
  CHECK(html.find("<table>") != std::string::npos);
  std::smatch m;
  std::string rest = html;
  size_t images = 0;
  while (std::regex_search(rest, m, std::regex("<img src=\"([^\"]+)\""))) {
    CHECK(fs::exists(out / m[1].str()));
    ++images;
    rest = m.suffix();
  }
  CHECK(images == 7);  // curves, the five breakdowns, the causes (lvdot-nc has false positives to show)
  // Runtime table and provenance.
  CHECK(md.find("## Table III: runtime, ms per scan") != std::string::npos);
  CHECK(md.find("storm-sil version ") != std::string::npos);
  CHECK(md.find("| lvdot-nc | `defaults` | - | - |") != std::string::npos);
  // Same inputs, same bytes.
  const auto again = test::temp_dir("report_again");
  REQUIRE(test::shell(fmt::format("report {} --out {} --title 'Test report'", in.string(), again.string())).first == 0);
  for (const char* f : {"README.md", "index.html", "report.json", "curves.png"})
    CHECK(test::read_file(out / f) == test::read_file(again / f));
}

TEST_CASE("storm report rejects missing and malformed results with exit 2", "[report]") {
  const auto dir = test::temp_dir("report_bad");
  const auto out = (dir / "out").string();
  CHECK(test::shell("report " + (dir / "none").string() + " --out " + out).first == 2);
  fs::create_directories(dir / "empty");
  const auto [rc_empty, log_empty] = test::shell("report " + (dir / "empty").string() + " --out " + out);
  CHECK(rc_empty == 2);
  CHECK_THAT(log_empty, Catch::Contains("no results.json"));
  fs::create_directories(dir / "bad");
  test::write_text(dir / "bad" / "results.json", "{\"schema\": \"storm-sil/results/1\", \"frames\": ");
  const auto [rc_bad, log_bad] = test::shell("report " + (dir / "bad").string() + " --out " + out);
  CHECK(rc_bad == 2);
  CHECK_THAT(log_bad, Catch::Contains("bad/results.json: not valid JSON"));
  fs::create_directories(dir / "other");
  test::write_text(dir / "other" / "results.json", "{\"schema\": \"something/else\"}");
  const auto [rc_other, log_other] = test::shell("report " + (dir / "other").string() + " --out " + out);
  CHECK(rc_other == 2);
  CHECK_THAT(log_other, Catch::Contains("schema 'something/else'"));
  fs::create_directories(dir / "partial");
  test::write_text(dir / "partial" / "results.json", "{\"schema\": \"storm-sil/results/1\"}");
  CHECK(test::shell("report " + (dir / "partial").string() + " --out " + out).first == 2);
  CHECK(test::shell("report " + small_results().string()).first == 2);  // no --out
  CHECK_FALSE(fs::exists(dir / "out" / "README.md"));
}

TEST_CASE("storm view writes a video with the frames and size asked for, and snapshots", "[report]") {
  const auto out = test::temp_dir("view");
  const auto [rc, log] = test::shell(
      fmt::format("view {}/scenarios/ci/box_crossing.yaml --detector storm-ng,dynablox --frames 5-14 --png-every 5 "
                  "--out {}",
                  kSrc, out.string()));
  INFO(log);
  REQUIRE(rc == 0);
  cv::VideoCapture v((out / "view.avi").string(), cv::CAP_OPENCV_MJPEG);
  REQUIRE(v.isOpened());
  CHECK(v.get(cv::CAP_PROP_FRAME_COUNT) == 10);
  // 10 x 10 m room at 56 px/m: 600 px per panel (+ 20 px margins) x 2, 646 + 24 px legend high.
  CHECK(v.get(cv::CAP_PROP_FRAME_WIDTH) == 1200);
  CHECK(v.get(cv::CAP_PROP_FRAME_HEIGHT) == 670);
  size_t frames = 0;
  for (cv::Mat f; v.read(f);) ++frames;
  CHECK(frames == 10);
  for (const char* png : {"view_000005.png", "view_000010.png", "view_000014.png"}) CHECK(fs::exists(out / png));
  CHECK_FALSE(fs::exists(out / "view_000006.png"));
  CHECK(test::shell(fmt::format("view {}/scenarios/ci/box_crossing.yaml --frames 5-500 --out {}", kSrc,
                                out.string()))
            .first == 2);
  CHECK(test::shell(fmt::format("view {}/scenarios/ci/box_crossing.yaml --frames x --out {}", kSrc, out.string()))
            .first == 2);
  CHECK(test::shell(fmt::format("view {}/scenarios/ci/box_crossing.yaml --detector nope --out {}", kSrc,
                                out.string()))
            .first == 2);
}
