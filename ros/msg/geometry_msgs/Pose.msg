# A position and an orientation (geometry_msgs/Pose).
Point position
Quaternion orientation
