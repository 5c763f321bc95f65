# Parameters of the scan_to_range node (ROS 2 parameter file:
# `--params-file config/scan_to_range.yaml`). It turns a planar laser scan
# (sensor_msgs/LaserScan on `scan`, a TurtleBot3's LDS say) into the two
# ultrasonic Range topics the brain and the reward node read, so a robot
# without an ultrasonic pair can run the brain.
scan_to_range:
  ros__parameters:
    robot: turtlebot3_burger        # robot profile (config/robots/NAME.yaml): turtlebot3_burger, epuck2, rosbot2
    use_sim_time: false             # bool, accepted as every ROS 2 node does (the Range stamps are the scan's)
    # Each sector stands for one ultrasonic sensor: the rays whose angle
    # (REP-103: CCW from the scanner's x axis) lies within
    # [angle - width/2, angle + width/2]; its Range is the nearest valid
    # return among them (REP-117: +inf when none within range_max, -inf
    # when a ray reads too close). The defaults match the simulated
    # HC-SR04 pair (0.4 rad outwards, 30 degree cones).
    left:
      angle: 0.4                    # rad, sector centre (positive: to the left)
      width: 0.52                   # rad, sector opening, published as the Range's field_of_view
      frame_id: ultrasonic_left     # frame of the published Range
    right:
      angle: -0.4                   # rad
      width: 0.52                   # rad
      frame_id: ultrasonic_right
    max_range: 0.0                  # m, largest range published (0: the scan's range_max); returns beyond read +inf
    radiation_type: ultrasound      # ultrasound or infrared, as the brain expects a ranger
    scan_qos:                       # QoS of the scan subscription
      reliability: best_effort      # best_effort (matches every writer) or reliable (matches only reliable writers)
      depth: 5                      # count, history kept
