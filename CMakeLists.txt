cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: PCL's CMake config (used by common/pcd.cpp) pulls in VTK, which fails without it.
project(storm_sil VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(STORM_BUILD_TESTS "Build the Catch2 tests" ON)
# Sanitizer and fuzzing builds (scripts/sanitize.sh): clang, -fsanitize=address,undefined on every
# target, libFuzzer targets under tests/fuzz. tcmalloc is left out there (it fights ASan's allocator).
option(STORM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(STORM_FUZZ "Build the libFuzzer targets (tests/fuzz, clang only)" OFF)
if(STORM_SANITIZE OR STORM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STORM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STORM_FUZZ needs clang (CXX=clang++ CC=clang), libFuzzer: libclang-rt-14-dev")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Only Debian 12 packages; nothing is downloaded during the build (scripts/setup.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(cxxopts REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Torch REQUIRED)  # Debian's libtorch-dev (CPU); BLAS: libopenblas0-openmp via alternatives
# tcmalloc: glibc malloc made LibTorch training 4-10x slower here (libtcmalloc-minimal4 ships no
# dev symlink, so the library is linked by its path).
if(STORM_SANITIZE OR STORM_FUZZ)
  set(TCMALLOC_LIB "")
else()
  find_library(TCMALLOC_LIB NAMES tcmalloc_minimal libtcmalloc_minimal.so.4 REQUIRED)
endif()

# Warnings live in one INTERFACE target that every project target links privately.
add_library(storm_warnings INTERFACE)
target_compile_options(storm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion)
add_library(storm::warnings ALIAS storm_warnings)

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/storm_version.hpp)

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(models)
add_subdirectory(detector)
add_subdirectory(scenarios)
add_subdirectory(harness)
add_subdirectory(reports)
add_subdirectory(cli)

if(STORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STORM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
