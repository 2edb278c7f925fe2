# A vector in free space (geometry_msgs/Vector3).
float64 x
float64 y
float64 z
