# How the flat data of a multi-array is shaped.

MultiArrayDimension[] dim  # the dimensions, outermost first
uint32 data_offset         # padding elements at the front of data
