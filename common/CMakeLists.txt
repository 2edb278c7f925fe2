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
storm_install_library(storm_common common common)
target_link_libraries(storm_common PUBLIC Eigen3::Eigen PRIVATE PkgConfig::NETTLE fmt::fmt storm::warnings)
# A binary inside the build tree finds the shipped files in the source tree; an installed one
# only under its own prefix (data_path.cpp).
target_compile_definitions(storm_common PRIVATE STORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                STORM_BUILD_DIR="${PROJECT_BINARY_DIR}"
                                                STORM_DATA_DIR="${STORM_DATA_DIR}")

# storm::pcd: PCD files through PCL's reader and writer (pcd.hpp has no PCL header). Its own
# library so that only what reads or writes PCD files (sim's writers, harness's recordings) links
# PCL. PCL's two libraries are linked by their files, not through PCL's CMake config, whose
# targets would link VTK, Qt and OpenNI into every program (and make users of the installed
# package find VTK): libpcl_io brings what it needs itself.
find_path(STORM_PCL_INCLUDE_DIR pcl/io/pcd_io.h PATH_SUFFIXES pcl-1.13 REQUIRED)
find_library(STORM_PCL_IO_LIB NAMES pcl_io REQUIRED)
find_library(STORM_PCL_COMMON_LIB NAMES pcl_common REQUIRED)
add_library(storm_pcd STATIC pcd.cpp)
add_library(storm::pcd ALIAS storm_pcd)
storm_install_library(storm_pcd common pcd)
target_include_directories(storm_pcd SYSTEM PRIVATE ${STORM_PCL_INCLUDE_DIR})
target_link_libraries(storm_pcd PRIVATE ${STORM_PCL_IO_LIB} ${STORM_PCL_COMMON_LIB} Eigen3::Eigen fmt::fmt storm::warnings)
