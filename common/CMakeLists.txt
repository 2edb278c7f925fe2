# storm::common: what several parts need and none owns. It includes nothing of the project.
#   atomic_file  crash-safe writes (temporary name, then rename) and stale-temporary cleanup
#   data_path    where the shipped scenario, report and model files are
#   pose_track   a sensor's pose over a scan and its interpolation (sim writes it, detectors de-skew)
#   sha256       model-file checksums and hashes, from Debian's nettle
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
add_library(storm_common STATIC
  atomic_file.cpp
  data_path.cpp
  pose_track.cpp
  sha256.cpp)
add_library(storm::common ALIAS storm_common)
target_include_directories(storm_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(storm_common PUBLIC Eigen3::Eigen PRIVATE PkgConfig::NETTLE fmt::fmt storm::warnings)
target_compile_definitions(storm_common PRIVATE STORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# storm::pcd: PCD files through PCL's reader and writer (pcd.hpp has no PCL header). Its own
# library so that only what reads or writes PCD files (sim's writers, harness's recordings) links
# PCL. PCL's CMake config pulls in VTK, which needs the C language (project(... C CXX)).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
add_library(storm_pcd STATIC pcd.cpp)
add_library(storm::pcd ALIAS storm_pcd)
target_include_directories(storm_pcd PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(storm_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(storm_pcd PRIVATE pcl_io pcl_common fmt::fmt storm::warnings)
