# A span of time (ROS 2).
int32 sec
uint32 nanosec
