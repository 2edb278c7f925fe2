// Catch2's main, and then the test folders (sim_helpers.hpp, temp_dir): removed when every test
// passed, kept and named when one failed or STORM_KEEP_TEST_DIRS is set, so a failure's files can
// be read. Before this a ctest run left about 2,000 folders (up to 50 MB each) in /tmp.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdlib>
#include <iostream>

#include "sim_helpers.hpp"

int main(int argc, char* argv[]) {
  const int failed = Catch::Session().run(argc, argv);
  const bool keep = failed != 0 || std::getenv("STORM_KEEP_TEST_DIRS") != nullptr;
  for (const auto& d : storm::test::finish_temp_dirs(keep)) std::cerr << "test folder kept: " << d.string() << "\n";
  return failed;
}
