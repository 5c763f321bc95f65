# A pose with its uncertainty.

Pose pose

# Row-major 6x6 covariance of (x, y, z, rotation about x, y, z).
float64[36] covariance
