# A free vector in 3D (velocity, acceleration, force...).

float64 x
float64 y
float64 z
