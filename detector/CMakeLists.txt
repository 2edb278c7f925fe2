add_library(storm_detector STATIC
  frame.cpp
  clustering.cpp
  detector.cpp
  dubins_ekf.cpp
  lvdot_nc.cpp
  motion_segmenter.cpp
  occupancy_grid.cpp
  storm_ng.cpp
  tracker.cpp)
add_library(storm::detector ALIAS storm_detector)
target_include_directories(storm_detector PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(storm_detector PUBLIC Eigen3::Eigen PRIVATE fmt::fmt storm::warnings)
