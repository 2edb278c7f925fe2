<?xml version="1.0"?>
<!-- Lets roslaunch find storm_node: build/ros/storm_sil/ (and <prefix>/share/storm-sil/ros/storm_sil/)
     holds this file, launch/ and the storm_node binary; put its parent folder on ROS_PACKAGE_PATH. -->
<package format="2">
  <name>storm_sil</name>
  <version>0.5.0</version>
  <description>STORM-SIL's storm_node: STORM, STORM NG, Dynablox or LV-DOT-NC live on a Livox Mid-360's topics.</description>
  <maintainer email="storm-sil@users.noreply.github.com">STORM-SIL</maintainer>
  <license>Proprietary</license>
  <buildtool_depend>cmake</buildtool_depend>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>topic_tools</exec_depend>
</package>
