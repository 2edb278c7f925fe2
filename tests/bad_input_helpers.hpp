// Helpers of the bad-input tests (test_bad_input.cpp, test_bad_input_rows.cpp): a storm command as a
// user types it, its exit code and what it printed; a small recording or scenario to spoil.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "sim_helpers.hpp"

namespace storm::test::bad {

inline const std::string kSrc = STORM_SOURCE_DIR;
inline const std::string kBox = kSrc + "/scenarios/ci/box_crossing.yaml";

/// A 5-scan recording of the box crossing (KITTI layout, or PCD files), with its truth.
inline std::filesystem::path recording(const std::string& name, const std::string& format = "kitti") {
  const auto dir = temp_dir("bad_" + name);
  const auto [rc, log] =
      shell(fmt::format("simulate {} --seconds 0.5 --format {} --quiet --out {}", kBox, format, (dir / "rec").string()));
  REQUIRE(rc == 0);
  return dir / "rec";
}

/// Runs `storm args`; checks the exit code and that the output contains `what`.
inline void expect(const std::string& args, int code, const std::string& what) {
  const auto [rc, out] = shell(args);
  INFO("storm " << args << "\n" << out);
  CHECK(rc == code);
  CHECK_THAT(out, Catch::Contains(what));
}

/// The box-crossing scenario with `from` replaced by `to`, written to a scratch folder.
inline std::string scenario_with(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(kBox);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  REQUIRE(s.find(from) != std::string::npos);
  s.replace(s.find(from), from.size(), to);
  const auto dir = temp_dir("bad_" + name);
  write_text(dir / "s.yaml", s);
  return (dir / "s.yaml").string();
}

}  // namespace storm::test::bad
