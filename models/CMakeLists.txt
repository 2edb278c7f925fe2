# storm::models: GridNet (LibTorch), its BEV encoding, the dataset reader and the training loop.
# LibTorch headers appear in gridnet.cpp, gridnet_cache.cpp and gridnet_net.cpp only (they compile slowly).
add_library(storm_models STATIC
  bev.cpp
  dataset.cpp
  gridnet.cpp
  gridnet_cache.cpp
  gridnet_config.cpp
  gridnet_net.cpp
  model_file.cpp
  train.cpp)
add_library(storm::models ALIAS storm_models)
storm_install_library(storm_models models models)
target_link_libraries(storm_models PUBLIC Eigen3::Eigen PRIVATE ${TORCH_LIBRARIES} storm::common fmt::fmt storm::warnings)
# LibTorch's headers are not -Wshadow / -Wconversion clean: keep them quiet, our code is checked.
set_source_files_properties(gridnet.cpp gridnet_cache.cpp gridnet_net.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-conversion;-Wno-unused-parameter;-Wno-pedantic")
target_include_directories(storm_models SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
