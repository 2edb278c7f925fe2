# An estimate of a position and velocity in free space (nav_msgs/msg/Odometry).
std_msgs/Header header
string child_frame_id
geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
