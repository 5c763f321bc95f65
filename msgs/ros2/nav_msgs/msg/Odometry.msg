# An estimate of position and velocity.
# The pose is in header.frame_id, the twist in child_frame_id.

std_msgs/Header header

# The frame that the pose places and the twist is expressed in.
string child_frame_id

geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
