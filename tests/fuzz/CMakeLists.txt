# libFuzzer targets (tests/fuzz/README.md): built with STORM_FUZZ=ON by scripts/sanitize.sh.
foreach(target scenario detector_config recording model detections)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE storm::scenarios storm::harness storm::models storm::detector)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_ros_messages fuzz_ros_messages.cpp)
target_link_libraries(fuzz_ros_messages PRIVATE storm::rosmsg)
target_link_options(fuzz_ros_messages PRIVATE -fsanitize=fuzzer)
# fuzz_model turns off LibTorch's backtraces (c10/util/Logging.h).
target_include_directories(fuzz_model SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(fuzz_model PRIVATE ${TORCH_LIBRARIES})
