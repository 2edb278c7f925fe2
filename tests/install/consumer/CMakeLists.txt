# A project of its own that uses an installed STORM-SIL (tests/install/check_install.sh builds it
# against a temporary prefix): find_package, two components, one program.
cmake_minimum_required(VERSION 3.25)
project(track_box LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(StormSil 0.5 REQUIRED COMPONENTS detector sim)
add_executable(track_box track_box.cpp)
target_link_libraries(track_box PRIVATE StormSil::detector StormSil::sim)
