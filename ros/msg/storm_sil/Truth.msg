# Ground truth of one simulated scan (storm simulate --format rosbag): topic /storm/truth.
std_msgs/Header header     # stamp: the scan's stamp (its last firing); frame_id: the world frame
float64 scan_start         # s, the scan's first firing, exact (ROS time rounds to the ns)
float64 scan_end           # s, its last firing, exact: the time its detections are for
geometry_msgs/Pose sensor  # the sensor's true pose at the stamp (odometry may be an estimate)
TrueObject[] objects
