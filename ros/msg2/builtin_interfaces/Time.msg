# A point in time (ROS 2): seconds and nanoseconds since the epoch.
int32 sec
uint32 nanosec
