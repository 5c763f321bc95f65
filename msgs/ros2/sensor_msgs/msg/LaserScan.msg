# A single scan from a planar laser range-finder (the LDS of a TurtleBot3,
# say). Angles are measured around the z axis of the frame, counter-
# clockwise, zero along x. REP-117: a range below range_min or above
# range_max is invalid; +Inf means no return within range_max, -Inf an
# object too close to measure, NaN an erroneous reading.

std_msgs/Header header  # stamp: acquisition time of the first ray

float32 angle_min  # start angle of the scan [rad]
float32 angle_max  # end angle of the scan [rad]
float32 angle_increment  # angular distance between measurements [rad]

float32 time_increment  # time between measurements [s]
float32 scan_time  # time between scans [s]

float32 range_min  # minimum range value [m]
float32 range_max  # maximum range value [m]

float32[] ranges  # range data [m]
float32[] intensities  # intensity data [device-specific units], may be empty
