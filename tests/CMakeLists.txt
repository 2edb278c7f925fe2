find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(storm_tests
  main.cpp
  run_helpers.cpp
  sim_helpers.cpp
  test_bad_input.cpp
  test_camera.cpp
  test_bad_input_rows.cpp
  test_cli.cpp
  test_mesh_trajectory.cpp
  test_scoring.cpp
  test_clustering.cpp
  test_detector_config.cpp
  test_dubins_ekf.cpp
  test_dynablox.cpp
  test_external.cpp
  test_faults.cpp
  test_fault_points.cpp
  test_fault_recordings.cpp
  test_gridnet.cpp
  test_gridnet_train.cpp
  test_gridnet_shipped.cpp
  test_bev_blobs.cpp
  test_gridnet_input.cpp
  test_gridnet_free_space.cpp
  test_hardening.cpp
  test_harness.cpp
  test_lab_worlds.cpp
  test_lvdot.cpp
  test_lvdot_uv.cpp
  test_mid360.cpp
  test_replay.cpp
  test_report.cpp
  test_motion_segmenter.cpp
  test_scenarios.cpp
  test_walkers.cpp
  test_worker.cpp
  test_storm_ng.cpp
  test_simulator.cpp
  test_slurm.cpp
  test_writers.cpp)
target_link_libraries(storm_tests PRIVATE storm::sim storm::scenarios storm::detector storm::models storm::harness storm::reports storm::cli storm::pcd Catch2::Catch2 storm::warnings opencv_videoio opencv_core ${TCMALLOC_LIB})
target_compile_definitions(storm_tests PRIVATE STORM_BINARY="$<TARGET_FILE:storm>" STORM_EXEC_CLIENT="$<TARGET_FILE:storm-exec-client>" STORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(storm_tests storm storm-exec-client)
# ROS 1 bags, where this build has them (ros/CMakeLists.txt).
if(TARGET storm_rosbag)
  target_sources(storm_tests PRIVATE test_rosbag.cpp)
  target_link_libraries(storm_tests PRIVATE storm::rosbag)
  # The real parts (tests/ros/): roscore on 127.0.0.1 and a free port, roslaunch of storm_node,
  # rosbag play and record; and bags written by python3-rosbag in every time convention.
  add_test(NAME ros.node COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/node_test.sh $<TARGET_FILE:storm>
                                 ${PROJECT_BINARY_DIR}/ros ${PROJECT_SOURCE_DIR}/scenarios/ci/human_04_short.yaml 6)
  add_test(NAME ros.node_custom COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/node_test.sh $<TARGET_FILE:storm>
                                        ${PROJECT_BINARY_DIR}/ros ${PROJECT_SOURCE_DIR}/scenarios/ci/human_04_short.yaml 4
                                        --livox-custom)
  add_test(NAME ros.python_bags COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/python_bags.sh $<TARGET_FILE:storm>
                                        ${PROJECT_SOURCE_DIR})
  set_tests_properties(ros.node ros.node_custom ros.python_bags PROPERTIES TIMEOUT 300)
endif()
target_sources(storm_tests PRIVATE test_rosmsg.cpp test_rosbag2.cpp)
target_link_libraries(storm_tests PRIVATE storm::rosmsg)
# ROS 2 recordings written by npm packages no code of ours wrote (tests/rosbag2/): storm-ng and
# storm track the box in each MCAP and SQLite convention; bad files exit 2 with their names.
# Not in the sanitizer builds: fuzz_rosbag2 covers the same parsers there, at a fraction of the time.
if(NOT STORM_SANITIZE AND NOT STORM_FUZZ)
  add_test(NAME rosbag2.replay COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rosbag2/rosbag2_test.sh $<TARGET_FILE:storm>
                                       ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/rosbag2-test)
  set_tests_properties(rosbag2.replay PROPERTIES LABELS rosbag2 TIMEOUT 600)
endif()
# --warn NoTests: a CTest whose filter matches no test case fails (a ';' in a test's name once cut
# the filter short, and eight test cases passed in CTest without running).
catch_discover_tests(storm_tests EXTRA_ARGS --warn NoTests)

# CLI smoke tests on the installed binary itself.
add_test(NAME cli.help COMMAND storm --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: storm <verb>")
add_test(NAME cli.version COMMAND storm --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^storm ${PROJECT_VERSION}")
foreach(verb demo run replay score report view soak suite merge slurm sweep dataset train simulate scenario bench)
  add_test(NAME cli.${verb}.help COMMAND storm ${verb} --help)
  set_tests_properties(cli.${verb}.help PROPERTIES PASS_REGULAR_EXPRESSION "example")
endforeach()
add_test(NAME cli.bench.sim.help COMMAND storm bench sim --help)
set_tests_properties(cli.bench.sim.help PROPERTIES PASS_REGULAR_EXPRESSION "example")
add_test(NAME cli.unknown_verb COMMAND storm frobnicate)
set_tests_properties(cli.unknown_verb PROPERTIES WILL_FAIL TRUE)

# storm slurm against a real Slurm (tests/slurm/slurm_test.sh): munged, slurmctld and slurmd on
# 127.0.0.1 in a temporary folder; a 3-shard job array of the CI suite and its merge job compared
# byte for byte with one machine's run, a cancelled shard resumed, a dataset in shards. Skipped
# (exit 77) where Slurm is not installed or not root. Not in the sanitizer builds: it checks the
# scheduling, which they do not change, at several times the run time.
if(NOT STORM_SANITIZE AND NOT STORM_FUZZ)
  add_test(NAME slurm.array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:storm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.array PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# The house rules (tests/check_layout.py): which folder may include which, no source file over 400
# lines, no function over 80 lines without its reason.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The docs (tests/docs/README.md): docs.static checks what needs no run (every fenced block labelled
# or marked, versions from CMakeLists.txt, the synopsis' and the prose's storm flags against --help);
# scripts/test.sh then runs every shell block. docs.selftest tests the matching itself.
add_test(NAME docs.static COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/run_docs.py --static
                                  --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR})
add_test(NAME docs.selftest COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/test_docrun.py)
set_tests_properties(docs.static docs.selftest PROPERTIES LABELS docs)
add_test(NAME layout.rules COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/check_layout.py ${PROJECT_SOURCE_DIR})

# Why the hand-written clustering and voxel walk stay (tests/bench/compare_pcl.cpp): each timed
# beside PCL's way of doing the same job. A measurement, not a test: run it by hand. Not in the
# sanitizer builds (PCL's templates compile slowly, and it checks nothing).
if(NOT STORM_SANITIZE AND NOT STORM_FUZZ)
  find_package(PCL 1.13 REQUIRED COMPONENTS common search kdtree segmentation filters)
  add_executable(compare_pcl bench/compare_pcl.cpp)
  target_include_directories(compare_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(compare_pcl PRIVATE storm::detector storm::scenarios storm::sim pcl_segmentation pcl_filters
                                            pcl_search pcl_kdtree pcl_common ${TCMALLOC_LIB})
  target_compile_definitions(compare_pcl PRIVATE STORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Installed, packaged and used from another project (tests/install/check_install.sh). Not in the
# sanitizer builds: their libraries need the sanitizers' runtime in every program that links them.
if(NOT STORM_SANITIZE AND NOT STORM_FUZZ)
  add_test(NAME install.package
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.package PROPERTIES TIMEOUT 900)
endif()
