# One 32-bit float.

float32 data
