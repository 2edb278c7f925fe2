# One return of a Livox LiDAR, as livox_ros_driver2 publishes it (xfer_format 1).
uint32 offset_time   # ns since the message's timebase
float32 x            # m, sensor frame
float32 y
float32 z
uint8 reflectivity   # 0..255
uint8 tag            # Livox return tag
uint8 line           # laser line
