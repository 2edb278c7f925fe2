# The storm command line: one file per verb, the shared option handling in options.cpp, the verbs'
# table and the exit codes in cli.cpp. storm_cli is a library so that the tests can call verbs.
add_library(storm_cli STATIC
  bench.cpp
  bench_gridnet.cpp
  bench_replay.cpp
  cli.cpp
  dataset.cpp
  demo.cpp
  evaluate.cpp
  fidelity.cpp
  job.cpp
  merge.cpp
  options.cpp
  recording.cpp
  replay.cpp
  report.cpp
  run.cpp
  scenario.cpp
  score.cpp
  simulate.cpp
  slurm.cpp
  slurm_plan.cpp
  camera_writer.cpp
  soak.cpp
  suite.cpp
  suite_flags.cpp
  sweep.cpp
  train.cpp
  view.cpp)
add_library(storm::cli ALIAS storm_cli)
target_include_directories(storm_cli PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(storm_cli storm_version)
target_link_libraries(storm_cli PUBLIC storm::harness storm::reports cxxopts::cxxopts PRIVATE storm::rosmsg yaml-cpp opencv_imgproc opencv_imgcodecs opencv_videoio storm::warnings)
find_package(Threads REQUIRED)
target_link_libraries(storm_cli PRIVATE Threads::Threads)
# Bags in storm replay / simulate / run / score where ROS 1 is installed (ros/CMakeLists.txt).
if(TARGET storm_rosbag)
  target_link_libraries(storm_cli PRIVATE storm::rosbag)
  target_compile_definitions(storm_cli PRIVATE STORM_HAVE_ROS=1)
endif()

add_executable(storm main.cpp)
target_link_libraries(storm PRIVATE storm::cli storm::warnings ${TCMALLOC_LIB})
install(TARGETS storm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
