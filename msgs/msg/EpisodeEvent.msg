# The start or the end of one episode of the navigation task.
#
# An episode starts with a freshly drawn scenario (start pose, target,
# obstacles) and ends when the robot reaches the target, collides, or runs
# out of time. The simulator publishes one STARTED event and one ending event
# (REACHED, COLLIDED or TIMED_OUT, or TRUNCATED when a training budget cuts
# the episode short) per episode, on /episode with reliable,
# transient-local QoS (depth >= 10), so that late joiners still get the
# latest events. Evaluation tools count successes from these events.

# stamp: sim time of the event.
# frame_id: the frame of the poses below (the arena's fixed frame, "odom").
std_msgs/Header header

# Values of `event`.
uint8 STARTED=0    # a new episode began: robot at the start pose
uint8 REACHED=1    # the robot got within the success radius of the target
uint8 COLLIDED=2   # the robot touched an obstacle or a wall
uint8 TIMED_OUT=3  # the episode's time limit ran out first
uint8 TRUNCATED=4  # the phase's time budget ran out first: the episode is abandoned, with no outcome

# Episode number, counting from 0 in each run; the STARTED and the ending
# event of one episode carry the same number.
uint32 episode

# What happened: STARTED, REACHED, COLLIDED, TIMED_OUT or TRUNCATED.
uint8 event

# Phase of the experiment, free text; the project uses "train" (weights
# learn, motor babbling on) and "test" (weights frozen).
string phase

# Sim time since the episode started [s]; 0 for STARTED.
float64 duration

# Distance the robot has travelled since the episode started [m] (sum of
# the lengths of its steps); 0 for STARTED.
float64 path_length

# Distance from the start position to the target, in a straight line,
# ignoring obstacles [m]. With path_length this gives the path efficiency
# straight_line_distance / path_length of a successful episode.
float64 straight_line_distance

# Distance from the robot's position to the target at the time of the
# event [m]: equal to straight_line_distance for STARTED, below the success
# radius for REACHED, how far it still was for COLLIDED and TIMED_OUT.
float64 distance_to_target

# Seed the scenario was drawn from; replaying it gives the same start pose,
# target and obstacles (baselines run on the same scenarios).
uint64 scenario_seed

# Start pose of the robot in header.frame_id: position [m] and heading
# (yaw, counter-clockwise from the x axis) [rad].
float64 start_x      # [m]
float64 start_y      # [m]
float64 start_theta  # [rad], in (-pi, pi]

# Position of the target (its centre) in header.frame_id [m].
float64 target_x  # [m]
float64 target_y  # [m]
