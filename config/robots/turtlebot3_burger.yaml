# Robot profile: ROBOTIS TurtleBot3 Burger, the default robot (`-p robot:=turtlebot3_burger`).
#
# A robot profile is an ordinary ROS 2 parameter file. It is laid over the
# shipped defaults (config/*.yaml) and under the user's --params-file and -p
# overrides, for every node it has a section for. It holds the robot's
# physical numbers only: the simulated robot and its sensors, the brain's
# encoding and decoding scaled to them (speeds, sensor ranges, limits), and
# the reward node's rule. The network is never in a profile, so one network
# configuration serves every robot.
#
# These are the numbers of config/simulator.yaml, brain.yaml and reward.yaml
# (a test keeps them equal, so selecting this profile changes nothing).
# Burger: wheel radius 33 mm, wheel separation 160 mm, 0.22 m/s and
# 2.84 rad/s top speeds (ROBOTIS e-Manual, TurtleBot3 specifications); the
# sonars and fisheye colour cameras are the extension this project assumes.
simulator:
  ros__parameters:
    robot: turtlebot3_burger
    reward:
      near_obstacle:
        distance: 0.4               # m
        gain: 5.0                   # 1/m
      heading_range: 6.0            # m
    world:
      arena: { size_x: 4.0, size_y: 4.0 }                # m
      robot:
        wheel_radius: 0.033         # m
        axle_length: 0.160          # m
        footprint_radius: 0.105     # m
        max_wheel_speed: 6.67       # rad/s (0.22 m/s at the rim)
      ultrasonic:                   # two HC-SR04-like sonars, 0.4 rad outwards
        left: { x: 0.07, y: 0.05, yaw: 0.4 }
        right: { x: 0.07, y: -0.05, yaw: -0.4 }
        min_range: 0.02             # m
        max_range: 4.0              # m
        field_of_view: 0.5236       # rad
      colour:                       # two fisheye blob trackers, 0.9 rad outwards
        left: { x: 0.08, y: 0.03, yaw: 0.9 }
        right: { x: 0.08, y: -0.03, yaw: -0.9 }
        max_range: 6.0              # m
        field_of_view: 3.0          # rad
      obstacles:
        min_side: 0.2               # m
        max_side: 0.6               # m
        min_gap: 0.3                # m
        wall_margin: 0.3            # m
      target:
        radius: 0.1                 # m
        clearance: 0.3              # m
        colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }
      episode:
        target_reached_distance: 0.15   # m
        min_start_target_distance: 1.5  # m
        start_clearance: 0.1            # m
brain:
  ros__parameters:
    robot: turtlebot3_burger
    encoding:
      target:
        colour: [0.9, 0.1, 0.1]
        colour_tolerance: 0.2
      obstacle:
        near: 0.15                  # m
        far: 0.8                    # m
    decoding:
      base_speed: 0.2               # m/s
      max_angular: 1.5              # rad/s
      slow_range: 0.6               # m
      stop_range: 0.2               # m
      limits:
        max_linear: 0.22            # m/s
        max_angular: 2.84           # rad/s
        wheel_radius: 0.033         # m
        axle_length: 0.160          # m
        max_wheel_speed: 6.67       # rad/s
reward:
  ros__parameters:
    robot: turtlebot3_burger
    rule:
      target_colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }
      colour_tolerance: 0.2
      reached_intensity: 0.3        # both colour sensors at or above: target within about 0.3 m, ahead
      collision_range: 0.03         # m
      near_obstacle:
        distance: 0.25              # m
        gain: 10.0                  # 1/m
launcher:
  ros__parameters:
    robot: turtlebot3_burger
