# Velocity in free space: linear and angular parts.

Vector3 linear
Vector3 angular
