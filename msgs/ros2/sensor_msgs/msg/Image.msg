# An uncompressed image: height rows of step bytes each, row-major from the
# top-left pixel; encoding names the pixel layout (mono8: one byte per pixel).

std_msgs/Header header  # stamp: acquisition time; frame: the camera (empty: not spatial)
uint32 height           # rows
uint32 width            # columns
string encoding         # pixel layout, e.g. mono8, rgb8
uint8 is_bigendian      # byte order of multi-byte pixels
uint32 step             # row length in bytes
uint8[] data            # height * step bytes
