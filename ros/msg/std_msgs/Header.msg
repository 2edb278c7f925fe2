# Standard metadata for higher-level stamped data types (std_msgs/Header).
uint32 seq
time stamp
string frame_id
