# One tracked moving object, world frame, at the message's stamp.
uint32 id
geometry_msgs/Point position
geometry_msgs/Vector3 velocity  # m/s
geometry_msgs/Point box_min     # its points' axis-aligned box
geometry_msgs/Point box_max
