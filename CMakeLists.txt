cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: PCL's CMake config (used by common/pcd.cpp) pulls in VTK, which fails without it.
project(storm_sil VERSION 0.5.0 LANGUAGES C CXX)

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

# storm_version.hpp: the version and the commit (git describe of the source tree, at every build;
# "unknown" outside a git checkout). Written only when it changes.
add_custom_target(storm_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/storm_version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/storm_version.hpp
  COMMENT "storm_version.hpp")

# Installation (README, "Three ways in"): binaries in bin/, the libraries and public headers of
# common, sim, models, detector and scenarios with a CMake package (find_package(StormSil)), the
# shipped data in share/storm-sil/. storm_install_library() gives a library its include paths for
# both trees and installs it and its folder's headers.
include(GNUInstallDirs)
set(STORM_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/storm-sil)
set(STORM_DATA_DIR ${CMAKE_INSTALL_DATADIR}/storm-sil)
set(STORM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/StormSil)
function(storm_install_library target folder export_name)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${STORM_INCLUDE_DIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT StormSilTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/storm-sil)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${STORM_INCLUDE_DIR}/${folder}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()
install(TARGETS storm_warnings EXPORT StormSilTargets)

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(models)
add_subdirectory(detector)
add_subdirectory(scenarios)
add_subdirectory(harness)
add_subdirectory(reports)
add_subdirectory(ros)
add_subdirectory(cli)

# The package: targets StormSil::common, ::sim, ::models, ::detector, ::scenarios (and ::pcd, which
# sim links), a version file (same major version compatible), the dependencies found per component.
include(CMakePackageConfigHelpers)
install(EXPORT StormSilTargets NAMESPACE StormSil:: DESTINATION ${STORM_CMAKE_DIR})
configure_package_config_file(cmake/StormSilConfig.cmake.in ${PROJECT_BINARY_DIR}/StormSilConfig.cmake
                              INSTALL_DESTINATION ${STORM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/StormSilConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/StormSilConfig.cmake ${PROJECT_BINARY_DIR}/StormSilConfigVersion.cmake
        DESTINATION ${STORM_CMAKE_DIR})
# The shipped data, found by an installed storm relative to its own prefix (common/data_path.hpp).
foreach(dir ci paper platform reference stress suites training)
  install(DIRECTORY scenarios/${dir} DESTINATION ${STORM_DATA_DIR}/scenarios)
endforeach()
install(FILES models/gridnet.pt models/recipe.yaml models/README.md DESTINATION ${STORM_DATA_DIR}/models)
install(FILES reports/plots.py reports/paper_tables.csv DESTINATION ${STORM_DATA_DIR}/reports)
install(DIRECTORY detector/configs DESTINATION ${STORM_DATA_DIR}/detector)
install(FILES harness/clients/example_client.py DESTINATION ${STORM_DATA_DIR}/clients
        PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(FILES README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# A Debian package (cpack -G DEB in the build folder): storm-sil_<version>_amd64.deb, installing
# under /usr, its library dependencies computed by dpkg-shlibdeps (dpkg-dev).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME storm-sil)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "STORM-SIL <storm-sil@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Simulation-in-the-loop harness for the STORM LiDAR dynamic-object detector")
set(CPACK_PACKAGE_DESCRIPTION "A Livox Mid-360 simulator (Embree) with exact ground truth, the STORM detector and its baselines, scored across clutter levels; the storm command, the detector and simulator libraries with a CMake package, the scenario library and the shipped GridNet model.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Beside the libraries: the figures' interpreter, and the faster BLAS LibTorch is meant to use here.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, libopenblas0-openmp")
include(CPack)

if(STORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STORM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
