# One distance reading of an active ranger (ultrasound, infrared) that is
# valid across an arc. Jazzy layout, with the trailing variance field.
# REP-117: +Inf when nothing is in range, -Inf when something is too close
# to measure (fixed-distance rangers give only these two).

std_msgs/Header header  # stamp: when the reading was taken; frame: the sensor

# Values of radiation_type.
uint8 ULTRASOUND=0
uint8 INFRARED=1

uint8 radiation_type  # ULTRASOUND or INFRARED

float32 field_of_view  # opening angle of the arc [rad], centred on the x axis

float32 min_range  # [m]
float32 max_range  # [m]

float32 range  # [m]; readings outside [min_range, max_range] are to be discarded

float32 variance  # [m^2]; 0 means unknown
