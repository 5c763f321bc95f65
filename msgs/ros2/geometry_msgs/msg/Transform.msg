# The transform from a parent frame to a child frame.

Vector3 translation
Quaternion rotation
