# One 64-bit float.

float64 data
