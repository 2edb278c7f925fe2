add_library(storm_harness STATIC
  cmd_bench.cpp
  cmd_evaluate.cpp
  cmd_fidelity.cpp
  cmd_report.cpp
  external.cpp
  fidelity.cpp
  cmd_models.cpp
  cmd_run.cpp
  cmd_scenario.cpp
  cmd_simulate.cpp
  cmd_soak.cpp
  cmd_suite.cpp
  cmd_view.cpp
  cli.cpp
  detector_config.cpp
  frame_from_scan.cpp
  progress.cpp
  recorded.cpp
  recording.cpp
  report.cpp
  report_doc.cpp
  report_sections.cpp
  results.cpp
  frame_score.cpp
  run.cpp
  source.cpp
  suite.cpp
  suite_output.cpp
  scoring.cpp
  sha256.cpp)
add_library(storm::harness ALIAS storm_harness)
target_include_directories(storm_harness PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(storm_harness PUBLIC storm::sim storm::scenarios storm::detector storm::models cxxopts::cxxopts fmt::fmt nlohmann_json::nlohmann_json PRIVATE yaml-cpp opencv_imgproc opencv_imgcodecs opencv_videoio storm::warnings)

add_executable(storm main.cpp)
target_link_libraries(storm PRIVATE storm::harness storm::warnings ${TCMALLOC_LIB})
target_compile_definitions(storm_harness PRIVATE STORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(storm_harness PRIVATE Threads::Threads)

# The example external detector (harness/clients/): the exec protocol around a built-in detector.
add_executable(storm-exec-client clients/builtin_client.cpp)
target_link_libraries(storm-exec-client PRIVATE storm::detector storm::warnings ${TCMALLOC_LIB})
