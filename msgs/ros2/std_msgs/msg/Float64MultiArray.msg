# A multi-array of 64-bit floats.

MultiArrayLayout layout  # shape of data
float64[] data           # the values
