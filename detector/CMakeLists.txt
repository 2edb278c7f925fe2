add_library(storm_detector STATIC
  frame.cpp
  clustering.cpp
  detector.cpp
  dubins_ekf.cpp
  dynablox/clustering.cpp
  dynablox/dynablox.cpp
  dynablox/ever_free.cpp
  dynablox/projective_integrator.cpp
  dynablox/tsdf_layer.cpp
  lvdot/classifier.cpp
  lvdot/config.cpp
  lvdot/dbscan.cpp
  lvdot/depth_detector.cpp
  lvdot/fusion.cpp
  lvdot/lidar_detector.cpp
  lvdot/lvdot.cpp
  lvdot/preprocess.cpp
  lvdot/tracker.cpp
  lvdot/uv_detector.cpp
  motion_segmenter.cpp
  occupancy_grid.cpp
  storm_ng.cpp
  tracker.cpp
  worker.cpp)
add_library(storm::detector ALIAS storm_detector)
storm_install_library(storm_detector detector detector)
# LV-DOT's stages use what the original uses: PCL's VoxelGrid (lvdot/preprocess.cpp, the one file
# with a PCL header; libpcl_filters by its file, as storm::pcd links PCL) and OpenCV's resize and
# blur in the UV detector.
find_library(STORM_PCL_FILTERS_LIB NAMES pcl_filters REQUIRED)
set_source_files_properties(lvdot/preprocess.cpp PROPERTIES COMPILE_OPTIONS "-isystem;${STORM_PCL_INCLUDE_DIR}")
target_link_libraries(storm_detector PUBLIC storm::common Eigen3::Eigen
                      PRIVATE storm::models fmt::fmt opencv_imgproc opencv_core ${STORM_PCL_FILTERS_LIB}
                              ${STORM_PCL_COMMON_LIB} storm::warnings)
