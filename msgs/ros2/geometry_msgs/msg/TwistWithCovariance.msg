# A twist with its uncertainty.

Twist twist

# Row-major 6x6 covariance of (vx, vy, vz, wx, wy, wz).
float64[36] covariance
