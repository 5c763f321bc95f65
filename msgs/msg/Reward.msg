# A reward or punishment for the learning robot: the signal that sets the
# brain's dopamine level (dopamine-modulated STDP).
#
# Published by the simulator, which derives it from ground truth, or on a
# real robot by a reward node that derives it from the robot's own sensors,
# on /reward with reliable QoS. A judge may publish a neutral reward
# (reward = 0, cause = NONE) for every sensor frame, so that subscribers can
# see it is alive; non-zero rewards are published when their cause occurs.

# stamp: the stamp of the sensor frame this reward judges (not the time it
# was computed), so that the brain can line it up with its inputs.
# frame_id: the robot's base frame ("base_link"), or empty.
std_msgs/Header header

# Values of `cause`.
# No particular cause: a neutral reward (reward = 0) or one of unspecified
# origin.
uint8 NONE=0
# The robot reached the target: reward > 0 (the paper sets dopamine to +1).
uint8 TARGET_REACHED=1
# The robot collided with an obstacle or a wall: punishment, reward < 0
# (the paper sets dopamine to -1).
uint8 COLLISION=2
# The nearest obstacle is closer than the punishment threshold, without
# contact yet: punishment, reward < 0.
uint8 OBSTACLE_NEAR=3
# A shaped reward from progress towards the target (distance or heading to
# it) or from the clearance to obstacles: either sign, usually smaller in
# magnitude than the others. Which shaping terms are used is set in the
# judge's parameters.
uint8 SHAPING=4

# Positive: reward; negative: punishment; 0: neutral. Dimensionless, in
# [-1, 1] by convention (the paper's dopamine levels).
float32 reward

# Why: NONE, TARGET_REACHED, COLLISION, OBSTACLE_NEAR or SHAPING.
uint8 cause
