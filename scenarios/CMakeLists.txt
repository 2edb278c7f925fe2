add_library(storm_scenarios STATIC
  builder.cpp
  camera_loader.cpp faults_loader.cpp
  flight_paths.cpp
  free_space.cpp
  ground_paths.cpp
  human.cpp
  loader.cpp
  obstacles.cpp
  quadcopter.cpp
  suite_loader.cpp
  topview.cpp)
add_library(storm::scenarios ALIAS storm_scenarios)
storm_install_library(storm_scenarios scenarios scenarios)
target_link_libraries(storm_scenarios PUBLIC storm::sim PRIVATE yaml-cpp opencv_imgproc opencv_imgcodecs storm::warnings)
