# One moving object's ground truth at a scan's stamp, world frame (storm simulate --format rosbag).
uint32 id
string name
string kind                     # human | quadcopter | box | ...
geometry_msgs/Point center      # of its box (what --scoring strict matches)
geometry_msgs/Point reference   # what motion capture tracks (a person's hardhat marker; the paper's point)
geometry_msgs/Point box_min     # its axis-aligned box
geometry_msgs/Point box_max
geometry_msgs/Vector3 velocity  # m/s, of the reference
uint32 returns                  # points of this scan on it (visibility)
float64 proximity               # m to the nearest static obstacle; -1: none
