add_library(storm_sim STATIC
  builtin_scenes.cpp
  footprint.cpp
  io.cpp
  mesh.cpp
  mid360.cpp
  simulator.cpp
  trajectory.cpp
  world.cpp
  sha256.cpp
  writers.cpp)
add_library(storm::sim ALIAS storm_sim)
target_include_directories(storm_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(storm_sim PUBLIC Eigen3::Eigen fmt::fmt PRIVATE embree storm::warnings)
if(STORM_FUZZ)
  # The digest is checked against the FIPS vectors (tests/test_report.cpp); without libFuzzer's
  # comparison tracing it is ~10x faster, and model files are hashed on every fuzz_model input.
  set_source_files_properties(sha256.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=fuzzer-no-link;-O2")
endif()
