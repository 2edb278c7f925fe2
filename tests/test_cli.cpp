// The CLI's verbs and help, through the binary.
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <string>

namespace {
std::pair<int, std::string> shell(const std::string& args) {
  const std::string cmd = std::string(STORM_BINARY) + " " + args + " 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = std::fread(buf.data(), 1, buf.size(), f)) out.append(buf.data(), n);
  const int status = ::pclose(f);
  return {WEXITSTATUS(status), out};
}
}  // namespace

TEST_CASE("storm demo prints one summary line per scan", "[cli]") {
  const auto [rc, out] = shell("demo --seconds 1");
  CHECK(rc == 0);
  CHECK(out.find("frame  stamp[s]  points") != std::string::npos);
  CHECK(out.find("demo: 10 scans (1.0 s simulated)") != std::string::npos);
}

TEST_CASE("errors name the bad value and point to --help", "[cli][errors]") {
  auto [rc, out] = shell("simulate --demo --seconds 0 --out /tmp/never");
  CHECK(rc == 2);
  CHECK(out.find("--seconds 0: allowed 0.1 <= seconds <= 3600") != std::string::npos);
  CHECK(out.find("storm simulate --help") != std::string::npos);
  std::tie(rc, out) = shell("simulate --demo --out /proc/forbidden/dir");
  CHECK(rc == 1);
  CHECK(out.find("/proc/forbidden") != std::string::npos);
  std::tie(rc, out) = shell("nope");
  CHECK(rc == 2);
  CHECK(out.find("unknown verb 'nope'") != std::string::npos);
}
