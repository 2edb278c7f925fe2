# libFuzzer targets (tests/fuzz/README.md): built with STORM_FUZZ=ON by scripts/sanitize.sh.
foreach(target scenario detector_config recording model detections)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE storm::scenarios storm::harness storm::models storm::detector)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
