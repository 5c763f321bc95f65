# Robot profile: a ROSbot-2-like robot (Husarion ROSbot 2, driven as a
# differential drive) (`-p robot:=rosbot2`). See turtlebot3_burger.yaml for
# what a profile is and how it is layered.
#
# Numbers from Husarion's ROSbot 2 documentation (husarion.com/manuals):
# 200 x 235 mm body, 85 mm wheels, 1.0 m/s top speed; the four-wheel skid
# steer is modelled as two wheels 192 mm apart (the track width, rounded;
# skid steering turns less than that predicts, so check the turn rate on
# the real robot). Sensors:
# - range: the two front VL53L0X time-of-flight sensors (fl, fr), about
#   25 deg cones, 3 cm to 2 m.
# - colour: the Orbbec Astra's RGB camera (about 1.05 rad = 60 deg
#   horizontal), its image read as a left and a right half: two views from
#   the same point, axes 0.13 rad either side of forward, 0.78 rad wide.
simulator:
  ros__parameters:
    robot: rosbot2
    reward:
      near_obstacle:
        distance: 0.6               # m
        gain: 3.3                   # 1/m
      heading_range: 7.0            # m
    world:
      arena: { size_x: 5.0, size_y: 5.0 }                # m
      robot:
        wheel_radius: 0.0425        # m
        axle_length: 0.192          # m
        footprint_radius: 0.155     # m, half the body's diagonal
        max_wheel_speed: 23.53      # rad/s, 1.0 m/s at the rim
      ultrasonic:                   # VL53L0X time-of-flight sensors fl and fr
        left: { x: 0.1, y: 0.08, yaw: 0.2 }
        right: { x: 0.1, y: -0.08, yaw: -0.2 }
        min_range: 0.03             # m
        max_range: 2.0              # m
        field_of_view: 0.44         # rad
      colour:                       # the Astra RGB camera's left and right image halves
        left: { x: 0.1, y: 0.005, yaw: 0.13 }
        right: { x: 0.1, y: -0.005, yaw: -0.13 }
        max_range: 7.0              # m, the arena's diagonal
        field_of_view: 0.78         # rad
      obstacles:
        min_side: 0.3               # m
        max_side: 0.8               # m
        min_gap: 0.45               # m (> the 0.31 m footprint)
        wall_margin: 0.4            # m
      target:
        radius: 0.15                # m
        clearance: 0.4              # m
        colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }
      episode:
        target_reached_distance: 0.25   # m
        min_start_target_distance: 2.0  # m
        start_clearance: 0.15           # m
brain:
  ros__parameters:
    robot: rosbot2
    encoding:
      target:
        colour: [0.9, 0.1, 0.1]
        colour_tolerance: 0.2
      obstacle:
        near: 0.25                  # m
        far: 1.2                    # m
    decoding:
      # Speeds scale with the robot; turn rates do not (see epuck2.yaml).
      base_speed: 0.3               # m/s
      max_angular: 1.5              # rad/s
      slow_range: 0.9               # m
      stop_range: 0.3               # m
      limits:
        max_linear: 1.0             # m/s
        max_angular: 10.4           # rad/s (2 x 1.0 m/s / 192 mm)
        wheel_radius: 0.0425        # m
        axle_length: 0.192          # m
        max_wheel_speed: 23.53      # rad/s
reward:
  ros__parameters:
    robot: rosbot2
    rule:
      target_colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }
      colour_tolerance: 0.2
      reached_intensity: 0.6        # both image halves at or above: target within about 0.5 m, ahead
      collision_range: 0.03         # m
      near_obstacle:
        distance: 0.4               # m
        gain: 6.0                   # 1/m
launcher:
  ros__parameters:
    robot: rosbot2
