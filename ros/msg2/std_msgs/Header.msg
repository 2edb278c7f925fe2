# Standard metadata for higher-level stamped data types (ROS 2: no seq).
builtin_interfaces/Time stamp
string frame_id
