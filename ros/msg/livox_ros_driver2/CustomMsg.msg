# A Livox LiDAR frame, as livox_ros_driver2 publishes it (xfer_format 1).
std_msgs/Header header  # stamp: the frame's first point
uint64 timebase         # ns, the time of the first point
uint32 point_num        # points in this frame
uint8 lidar_id
uint8[3] rsvd
CustomPoint[] points
