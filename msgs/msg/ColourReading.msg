# One reading of a colour sensor: the colour of the most salient object in
# its view cone, and how salient it is.
#
# The sensor looks along the x axis of its own frame (REP-103) and sees
# objects whose bearing is within +-field_of_view/2 of that axis and whose
# distance is within [min_range, max_range]; obstacles occlude what lies
# behind them. Among the objects in view, the most salient one (highest
# intensity, below) is reported. The target and the obstacles have distinct
# colours, so the colour tells a consumer what it is looking at.
#
# Published by the simulator (or a real colour sensor / camera driver) on
# e.g. /colour/left and /colour/right, with sensor-data QoS.

# stamp: time of the reading (sim time under use_sim_time).
# frame_id: the sensor's frame, e.g. "colour_left_link".
std_msgs/Header header

# Colour of the most salient object in view, components in [0, 1].
# Nothing in view: all components 0, so a = 0 means "nothing seen"; when
# something is seen a = 1 (or the object's opacity, > 0).
std_msgs/ColorRGBA colour

# Salience of that object, in [0, 1] (dimensionless). 0 when nothing is seen;
# grows as the object gets closer and more central: 1 for an object at
# min_range on the optical axis, falling towards 0 at max_range or at the
# edge of the field of view.
float32 intensity

# Full opening angle of the view cone [rad].
float32 field_of_view

# Nearest distance at which objects are seen [m].
float32 min_range

# Farthest distance at which objects are seen [m].
float32 max_range
