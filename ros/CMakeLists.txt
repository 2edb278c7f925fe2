# storm::rosmsg: ROS 1 messages without ROS, and ROS 2 recordings without ROS 2 (always built; unit
# tests and fuzzers reach it anywhere):
#   wire        the serialized format
#   msg_def     message definitions and their MD5 sums (genmsg's rule); ros/msg/*.msg embedded
#   clouds      PointCloud2 (any per-point time field) and Livox CustomMsg decoded, both written
#   storm_msgs  our ground-truth and detections topics
#   scan_frames poses over time (odometry, /tf chains) and clouds as detector frames
#   pose_msgs   Odometry and TFMessage
#   cdr         ROS 2 definitions (ros/msg2/*.msg embedded) and CDR <-> ROS 1 bytes
#   mcap_reader, db3_reader, rosbag2_store: rosbag2 recordings (MCAP, SQLite) as a message store
#   recording_source: any message store (these, or ROS 1 bags) as a frame source for storm replay
#   marker_specs, mcap_writer, sim_mcap: MCAP written (storm simulate --format mcap, storm run --out)
# storm::rosbag (only where Debian's ROS 1 is installed; scripts/setup.sh installs it): bags read
# as a frame source and written by storm simulate / storm run, and storm_node, any built-in
# detector live on ROS topics.
set(STORM_ROS_MSGS
  std_msgs/Header geometry_msgs/Point geometry_msgs/Vector3 geometry_msgs/Quaternion geometry_msgs/Pose
  livox_ros_driver2/CustomPoint livox_ros_driver2/CustomMsg
  storm_sil/TrueObject storm_sil/Truth storm_sil/Detection storm_sil/Detections)
set(messages "")
foreach(m ${STORM_ROS_MSGS})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/msg/${m}.msg text)
  string(APPEND messages "    {\"${m}\", R\"storm_msg(${text})storm_msg\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/${m}.msg)
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/ros_messages.inc
     CONTENT "const std::pair<const char*, const char*> kShippedMessages[] = {\n@messages@};\n" @ONLY)
# ROS 2's texts where they differ from ROS 1's (ros/msg2/), and the types ROS 2 rigs record.
file(GLOB_RECURSE msg2_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg2 CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg2/*.msg)
list(SORT msg2_files)
set(messages "")
foreach(f ${msg2_files})
  string(REGEX REPLACE "\\.msg$" "" m ${f})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/msg2/${f} text)
  string(APPEND messages "    {\"${m}\", R\"storm_msg(${text})storm_msg\"},\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/ros_messages2.inc
     CONTENT "const std::pair<const char*, const char*> kShippedMessages2[] = {\n@messages@};\n" @ONLY)

find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(ZLIB REQUIRED)
add_library(storm_rosmsg STATIC bag_files.cpp wire.cpp msg_def.cpp clouds.cpp storm_msgs.cpp scan_frames.cpp
            pose_msgs.cpp cdr.cpp mcap_reader.cpp db3_reader.cpp rosbag2_store.cpp recording_source.cpp
            marker_specs.cpp mcap_writer.cpp sim_mcap.cpp sim_messages.cpp)
add_library(storm::rosmsg ALIAS storm_rosmsg)
target_include_directories(storm_rosmsg PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(storm_rosmsg PUBLIC storm::detector storm::harness fmt::fmt
                      PRIVATE PkgConfig::NETTLE PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::SQLITE3 ZLIB::ZLIB yaml-cpp
                              storm::warnings)

# Debian's ROS 1 (Noetic-era 1.15), found by its headers and libraries: the catkin CMake configs
# of rosbag pull in ROS 2's pluginlib (ament) on Debian 12, which fails outside a ROS 2 setup.
option(STORM_WITH_ROS "Build the ROS 1 bag reader/writer and storm_node where ROS 1 is installed" ON)
set(STORM_HAVE_ROS OFF PARENT_SCOPE)
if(NOT STORM_WITH_ROS)
  return()
endif()
set(ros_libs rosbag rosbag_storage roscpp roscpp_serialization rostime cpp_common topic_tools rosconsole xmlrpcpp
             console_bridge class_loader)
set(ros_found ON)
foreach(lib ${ros_libs})
  find_library(STORM_ROS_${lib} NAMES ${lib})
  if(NOT STORM_ROS_${lib})
    set(ros_found OFF)
  endif()
endforeach()
find_path(STORM_ROS_INCLUDE rosbag/bag.h)
find_path(STORM_ROS_MSGS_INCLUDE visualization_msgs/MarkerArray.h)
find_path(STORM_ROS_XMLRPC_INCLUDE XmlRpcValue.h PATH_SUFFIXES xmlrpcpp)
# rosbag/bag.h includes pluginlib (its encryption plugins), which Debian ships in ROS 2's layout
# (/usr/include/<package>/<package>/...), with the ROS 2 headers it uses.
set(ros_layout_includes "")
foreach(pkg pluginlib class_loader ament_index_cpp rcpputils rcutils)
  find_path(STORM_ROS_${pkg}_INCLUDE ${pkg} PATHS /usr/include/${pkg} NO_DEFAULT_PATH)
  if(NOT STORM_ROS_${pkg}_INCLUDE)
    set(ros_found OFF)
  endif()
  list(APPEND ros_layout_includes ${STORM_ROS_${pkg}_INCLUDE})
endforeach()
if(NOT ros_found OR NOT STORM_ROS_INCLUDE OR NOT STORM_ROS_MSGS_INCLUDE OR NOT STORM_ROS_XMLRPC_INCLUDE)
  message(STATUS "ROS 1 not found (librosbag-dev, libroscpp-dev, ... : scripts/setup.sh): no bag support, no storm_node")
  return()
endif()
message(STATUS "ROS 1 found: bags in storm replay/simulate/run, storm_node")
set(STORM_HAVE_ROS ON PARENT_SCOPE)
set(ros_link "")
foreach(lib ${ros_libs})
  list(APPEND ros_link ${STORM_ROS_${lib}})
endforeach()
find_package(Boost REQUIRED COMPONENTS system thread)

add_library(storm_rosbag STATIC bag_detections.cpp bag_source.cpp bag_writer.cpp markers.cpp)
add_library(storm::rosbag ALIAS storm_rosbag)
target_include_directories(storm_rosbag SYSTEM PUBLIC ${STORM_ROS_INCLUDE} ${STORM_ROS_MSGS_INCLUDE} ${STORM_ROS_XMLRPC_INCLUDE}
                                                     ${ros_layout_includes})
target_link_libraries(storm_rosbag PUBLIC storm::rosmsg storm::harness ${ros_link} Boost::system Boost::thread
                                   PRIVATE storm::common storm::warnings)
target_compile_definitions(storm_rosbag PUBLIC STORM_HAVE_ROS=1)

# storm_node is built into a ROS package folder, build/ros/storm_sil/ (package.xml, launch/, the
# binary), so that roslaunch finds it with ROS_PACKAGE_PATH=build/ros; installed the same way under
# <prefix>/share/storm-sil/ros/storm_sil/ (and in bin/).
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/storm_sil)
configure_file(package.xml ${package_dir}/package.xml COPYONLY)
configure_file(launch/storm_node.launch ${package_dir}/launch/storm_node.launch COPYONLY)
add_executable(storm_node storm_node.cpp)
set_target_properties(storm_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(storm_node PRIVATE storm::rosbag storm::harness storm::warnings ${TCMALLOC_LIB})
install(TARGETS storm_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS storm_node RUNTIME DESTINATION ${STORM_DATA_DIR}/ros/storm_sil)
install(FILES package.xml DESTINATION ${STORM_DATA_DIR}/ros/storm_sil)
install(FILES launch/storm_node.launch DESTINATION ${STORM_DATA_DIR}/ros/storm_sil/launch)
install(DIRECTORY msg DESTINATION ${STORM_DATA_DIR}/ros)
