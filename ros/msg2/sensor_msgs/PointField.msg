# One field of a point in a PointCloud2.
uint8 INT8    = 1
uint8 UINT8   = 2
uint8 INT16   = 3
uint8 UINT16  = 4
uint8 INT32   = 5
uint8 UINT32  = 6
uint8 FLOAT32 = 7
uint8 FLOAT64 = 8
string name      # name of the field
uint32 offset    # byte offset from the start of the point
uint8  datatype  # one of the constants above
uint32 count     # elements in the field
