# An orientation in free space, as a quaternion (geometry_msgs/Quaternion).
float64 x
float64 y
float64 z
float64 w
