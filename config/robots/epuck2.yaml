# Robot profile: GCtronic e-puck2 (`-p robot:=epuck2`). See
# turtlebot3_burger.yaml for what a profile is and how it is layered.
#
# Sources (GCtronic e-puck2 documentation, www.gctronic.com/doc, and the
# e-puck model of the Webots robot library, which is calibrated on it):
# - wheels: radius 20.5 mm (41 mm diameter), axle 53 mm; stepper motors of
#   1000 steps per wheel revolution, at most 1000 steps/s: 2 pi rad/s, so
#   0.129 m/s at the rim (the documented "about 13 cm/s").
# - body: 74 mm diameter.
# - range sensors: the two front infrared proximity sensors of the ring of
#   eight (prox7 front-left and prox0 front-right, about 17 deg either side
#   of forward). They see an obstacle only up to about 6-7 cm (reflected
#   IR), so the ranges below are short. (The e-puck2's VL53L0X
#   time-of-flight sensor reaches 2 m but is a single, forward one: the
#   brain needs a left and a right sensor.)
# - colour: the front camera (PO8030D, about 0.84 rad = 48 deg horizontal
#   field of view), its image read as a left half and a right half: two
#   views from the same point, axes 0.1 rad either side of forward, each
#   0.64 rad wide, so that both stay inside the camera's field.
# The arena is a small table-top one (1.2 m), the obstacles and target
# scaled to the robot (obstacle gaps wider than its 74 mm body).
simulator:
  ros__parameters:
    robot: epuck2
    reward:
      near_obstacle:
        distance: 0.06              # m, inside the IR range
        gain: 20.0                  # 1/m
      heading_range: 1.7            # m, the arena's diagonal
    world:
      arena: { size_x: 1.2, size_y: 1.2 }                # m
      robot:
        wheel_radius: 0.0205        # m
        axle_length: 0.053          # m
        footprint_radius: 0.037     # m
        max_wheel_speed: 6.283      # rad/s (1000 steps/s), 0.129 m/s at the rim
      ultrasonic:                   # IR proximity sensors prox7 and prox0 (on the body's edge, radius 35 mm)
        left: { x: 0.0334, y: 0.0103, yaw: 0.3 }
        right: { x: 0.0334, y: -0.0103, yaw: -0.3 }
        min_range: 0.002            # m
        max_range: 0.07             # m, farther obstacles reflect too little IR
        field_of_view: 0.5236       # rad
      colour:                       # the front camera's left and right image halves
        left: { x: 0.035, y: 0.002, yaw: 0.1 }
        right: { x: 0.035, y: -0.002, yaw: -0.1 }
        max_range: 1.7              # m, the arena's diagonal
        field_of_view: 0.64         # rad
      obstacles:
        min_side: 0.05              # m
        max_side: 0.15              # m
        min_gap: 0.1                # m (> the 74 mm body)
        wall_margin: 0.1            # m
      target:
        radius: 0.03                # m
        clearance: 0.08             # m
        colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }
      episode:
        target_reached_distance: 0.06   # m
        min_start_target_distance: 0.4  # m
        start_clearance: 0.03           # m
brain:
  ros__parameters:
    robot: epuck2
    encoding:
      target:
        colour: [0.9, 0.1, 0.1]
        colour_tolerance: 0.2
      obstacle:
        near: 0.01                  # m, full drive (the IR sensors' range scaled)
        far: 0.06                   # m, no drive
    decoding:
      # Speeds scale with the robot; turn rates do not (steering toward a
      # bearing is the same task at any size), so max_angular and the
      # network's turn gain stay those of the default robot.
      base_speed: 0.085             # m/s, so that base_speed + a full turn stays within the wheels
      max_angular: 1.5              # rad/s
      slow_range: 0.05              # m
      stop_range: 0.012             # m
      limits:
        max_linear: 0.128           # m/s
        max_angular: 4.86           # rad/s (2 x 0.129 m/s / 53 mm)
        wheel_radius: 0.0205        # m
        axle_length: 0.053          # m
        max_wheel_speed: 6.283      # rad/s
reward:
  ros__parameters:
    robot: epuck2
    rule:
      target_colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }
      colour_tolerance: 0.2
      reached_intensity: 0.62       # both image halves at or above: target within about 0.2 m, ahead
      collision_range: 0.004        # m
      near_obstacle:
        distance: 0.04              # m
        gain: 40.0                  # 1/m
launcher:
  ros__parameters:
    robot: epuck2
