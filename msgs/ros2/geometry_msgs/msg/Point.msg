# A position in 3D.

float64 x
float64 y
float64 z
