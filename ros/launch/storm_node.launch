<!-- storm_node: a built-in detector live (ros/README.md).
     ROS_PACKAGE_PATH=$PWD/build/ros roslaunch storm_sil storm_node.launch detector:=storm-ng
     Publishes /storm_node/detections (storm_sil/Detections), /storm_node/markers, /storm_node/poses,
     /storm_node/dynamic_points. -->
<launch>
  <arg name="detector" default="storm-ng"/>            <!-- storm | storm-ng | dynablox | lvdot-nc -->
  <arg name="config" default=""/>                      <!-- a detector YAML (detector/configs/example.yaml); empty: defaults -->
  <arg name="cloud_topic" default="/livox/lidar"/>     <!-- sensor_msgs/PointCloud2 or livox_ros_driver2/CustomMsg -->
  <arg name="odom_topic" default="/odom"/>             <!-- nav_msgs/Odometry of the sensor -->
  <arg name="static" default="false"/>                 <!-- true: a sensor at rest, no odometry -->
  <arg name="world_frame" default="world"/>
  <arg name="output" default="screen"/>
  <node pkg="storm_sil" type="storm_node" name="storm_node" output="$(arg output)" required="true">
    <param name="detector" value="$(arg detector)"/>
    <param name="config" value="$(arg config)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="static" value="$(arg static)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
  </node>
</launch>
