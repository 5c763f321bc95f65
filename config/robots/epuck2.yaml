# Robot profile: GCtronic e-puck2 (`-p robot:=epuck2`). See
# turtlebot3_burger.yaml for what a profile is and how it is layered.
#
# Sources (GCtronic e-puck2 documentation, www.gctronic.com/doc, and the
# e-puck model of the Webots robot library, which is calibrated on it):
# - wheels: radius 20.5 mm (41 mm diameter), axle 53 mm; stepper motors of
#   1000 steps per wheel revolution, at most 1000 steps/s: 2 pi rad/s, so
#   0.129 m/s at the rim (the documented "about 13 cm/s").
# - body: 74 mm diameter.
# - range sensors: two time-of-flight modules (ST VL53L1X, 27 deg cone, 4 cm
#   to 1.3 m in short-distance mode) of the Pi-puck extension board, which
#   takes up to six of them around the body; this profile uses a front-left
#   and a front-right one, at +-0.4 rad (set the yaw to how yours are
#   mounted: the board's own front-side modules look about +-0.8 rad
#   outwards, as the ARGoS Pi-puck model places them; with that layout the
#   untrained network collided in about 31 % of episodes, against 1.4 % at
#   +-0.4, see docs/experiments.md). Without an extension the e-puck2 has its ring of infrared
#   proximity sensors, which see an obstacle only up to about 6-7 cm, and
#   one forward VL53L0X (a single sensor: the brain needs a left and a
#   right one). With the two IR sensors in front (prox7, prox0) the robot
#   collided in 95 % of episodes, ground truth teaching or not, because
#   0.7 s of warning at its speed is too little; see docs/experiments.md.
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
        distance: 0.17              # m, the Burger's 0.4 m scaled by the speed ratio (0.085 / 0.2)
        gain: 12.0                  # 1/m, the Burger's 5 scaled inversely
      heading_range: 1.7            # m, the arena's diagonal
    world:
      arena: { size_x: 1.2, size_y: 1.2 }                # m
      robot:
        wheel_radius: 0.0205        # m
        axle_length: 0.053          # m
        footprint_radius: 0.037     # m
        max_wheel_speed: 6.283      # rad/s (1000 steps/s), 0.129 m/s at the rim
      ultrasonic:                   # the Pi-puck's VL53L1X time-of-flight modules, front-left and front-right, on the body's edge
        left: { x: 0.034, y: 0.014, yaw: 0.4 }
        right: { x: 0.034, y: -0.014, yaw: -0.4 }
        min_range: 0.04             # m, nearer reads -inf (REP-117)
        max_range: 1.3              # m, short-distance mode (robust in ambient light)
        field_of_view: 0.47         # rad (27 deg)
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
      # Ranges scale with the speed (0.085 / 0.2 of the Burger's), so that
      # the drive starts as many seconds before contact.
      obstacle:
        near: 0.065                 # m, full drive
        far: 0.34                   # m, no drive
    decoding:
      # Speeds scale with the robot; turn rates do not (steering toward a
      # bearing is the same task at any size), so max_angular and the
      # network's turn gain stay those of the default robot.
      base_speed: 0.085             # m/s, so that base_speed + a full turn stays within the wheels
      max_angular: 1.5              # rad/s
      slow_range: 0.255             # m
      stop_range: 0.085             # m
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
      collision_range: 0.01         # m, below the sensors' 4 cm: only a -inf (too near) reading
      near_obstacle:
        distance: 0.11              # m, the Burger's 0.25 m scaled by the speed ratio
        gain: 24.0                  # 1/m
launcher:
  ros__parameters:
    robot: epuck2
