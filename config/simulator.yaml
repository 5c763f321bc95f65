# Simulator node parameters (ROS 2 parameter-file format).
# Units are SI: m, s, rad, rad/s. Frames follow REP-103 (x forward, y left,
# yaw counter-clockwise). Doubles are written with a decimal point so that
# ROS 2 types them as double, not integer.
simulator:
  ros__parameters:
    robot: turtlebot3_burger        # robot profile (config/robots/NAME.yaml): turtlebot3_burger, epuck2, rosbot2
    # --- The node (crate snn-nav-simulator-node) -----------------------------
    # lockstep: the world advances one control period only after a command
    # answering the previous frame arrived (a learner runs as fast as it
    # computes); realtime: one period per control period of wall time.
    time_mode: lockstep
    use_sim_time: false             # bool, declared as on every ROS 2 node; the simulator publishes /clock itself
    realtime_factor: 1.0            # 1, simulated s per wall s in realtime mode
    control_period: 0.01            # s, sensor and command period (the paper's 10 ms encoding period)
    watchdog_timeout: 0.5           # s (simulated), realtime: stop the robot when commands stop (diff_drive_controller's default)
    lockstep_resend: 0.25           # s (wall), lockstep: re-send the frame when no command came, so no lost message deadlocks the loop
    cmd_vel_type: twist             # twist (e-puck, TurtleBot3 drivers) or twist_stamped (Jazzy diff_drive_controller)
    range_layout: jazzy             # sensor_msgs/Range layout published: jazzy (with variance) or humble (without: a robot built on Humble)
    sensor_qos:                     # QoS of the published sensor topics (ultrasonic, colour, odom)
      reliability: best_effort      # best_effort (rclcpp's SensorDataQoS) or reliable
      depth: 5                      # count, history kept per topic
    publish_clock: true             # bool, publish /clock (simulated time)
    sensor_period: 0.0              # s, realtime: publish the four sensor topics once per this period, as a 10-50 Hz driver does (0: every control period; odometry, clock, reward stay at the control period)
    record: ""                      # path of an MCAP file recording what this node publishes, plus the view's /tf and markers ("": none; snn-nav run has --record)
    noise_seed: 7                   # seed of the sensor noise generators
    noise_preset: none              # sensor noise preset (config/noise/NAME.yaml) laid over the robot profile: none, hcsr04, harsh
    faults:                         # fault injection for robustness experiments (all off by default)
      sensor_drop: 0.0              # 1, probability that each sensor message of a frame is not published
      sensor_delay: 0               # control periods, age of the published readings (sensing latency)
      seed: 11                      # seed of the loss draws
    frames:                         # REP-105 frame ids
      odom: odom
      base: base_link
      ultrasonic_left: ultrasonic_left
      ultrasonic_right: ultrasonic_right
      colour_left: colour_left
      colour_right: colour_right
    episodes:
      seed: 1                       # seed of the generated scenarios (episode i uses a seed derived from it and i)
      count: 0                      # count, episodes to run (0: without end)
      scenario_file: ""             # path of a scenario-set JSON to replay instead ("": generate)
      phase: run                    # label published in episode events
      autostart: true               # bool, start at once (false: wait for the launcher)
    # The reward the simulator publishes on `reward`, judged from ground
    # truth (crate snn-nav-reward, struct RewardConfig): the paper's +1 when
    # the target error falls below episode.target_reached_distance, -1 on
    # collision, and optional shaping (0 turns a term off).
    reward:
      target_reached: 1.0           # 1, reward on reaching the target
      collision: -1.0               # 1, punishment on collision
      near_obstacle:
        distance: 0.4               # m, clearance below which the clearance shaping applies
        gain: 5.0                   # 1/m, punishment per metre approached (reward per metre retreated) inside that distance
      heading_gain: 2.0             # 1/rad, reward per radian of target-bearing error removed, while the target is seen
      heading_range: 6.0            # m, the heading term applies while the target is this near
    # The world (crate snn-nav-world, struct WorldConfig). Every physical
    # number of the simulation lives here; the code has no defaults.
    world:
      arena:
        # The arena (= odom) frame has its origin at the arena's centre;
        # the walls are at x = +-size_x/2, y = +-size_y/2.
        size_x: 4.0                 # m, inner extent along x
        size_y: 4.0                 # m, inner extent along y
      robot:
        # TurtleBot3 Burger.
        wheel_radius: 0.033         # m
        axle_length: 0.160          # m, distance between the wheels
        footprint_radius: 0.105     # m, circular collision footprint (nav2's robot_radius for the Burger)
        max_wheel_speed: 6.67       # rad/s, either direction (0.22 m/s at the rim, the Burger's top speed)
      ultrasonic:
        # Two HC-SR04-like sonars at the front, looking 0.4 rad (23 deg) outwards.
        left:
          x: 0.07                   # m, forward of base_link
          y: 0.05                   # m, left of base_link
          yaw: 0.4                  # rad, CCW from forward
        right:
          x: 0.07                   # m
          y: -0.05                  # m
          yaw: -0.4                 # rad
        min_range: 0.02             # m, nearer echoes read -inf (REP-117)
        max_range: 4.0              # m, nothing nearer reads +inf (REP-117)
        field_of_view: 0.5236       # rad, full cone angle (30 deg: HC-SR04's ~15 deg half-angle)
        rays: 5                     # count, rays sampling the cone, edges included
        # Noise (all 0: exact, today's results); config/noise/*.yaml holds
        # presets, selected with noise_preset above.
        noise_std: 0.0              # m, constant part of the std of the additive Gaussian range noise
        noise_fraction: 0.0         # 1, part of the range-noise std proportional to the range (std = noise_std + noise_fraction * range)
        miss_probability: 0.0       # 1, probability that a reading is a missed echo (reads +inf, REP-117)
      colour:
        # Two wide-angle colour cameras (fisheye blob trackers) at the front,
        # looking 0.9 rad (52 deg) outwards: together they see 275 deg around
        # the robot, all but a sector behind it.
        left:
          x: 0.08                   # m, forward of base_link
          y: 0.03                   # m, left of base_link
          yaw: 0.9                  # rad, CCW from forward
        right:
          x: 0.08                   # m
          y: -0.03                  # m
          yaw: -0.9                 # rad
        max_range: 6.0              # m, farthest visible distance (the arena's diagonal is 5.7 m)
        field_of_view: 3.0          # rad, full horizontal field of view (172 deg, fisheye)
        rays: 9                     # count, rays sampling the view for obstacles (sector centres)
        intensity_noise_std: 0.0    # 1, std of additive Gaussian intensity noise (intensity is in [0, 1])
        miss_probability: 0.0       # 1, probability that a reading loses its detection (reads nothing seen: intensity 0)
      obstacles:
        count: 3                    # count, obstacles per scenario (the paper's headline setting)
        min_side: 0.2               # m, smallest side length
        max_side: 0.6               # m, largest side length
        random_yaw: true            # bool, random yaw in [-pi/2, pi/2) (false: axis-aligned)
        min_gap: 0.3                # m, smallest obstacle-obstacle distance (> robot diameter: always passable)
        wall_margin: 0.3            # m, smallest obstacle-wall distance
        colour: { r: 0.1, g: 0.3, b: 0.9, a: 1.0 }   # 1 (each component in [0, 1]), blue
        # Moving obstacles (0 and 0: static). Each obstacle moves at `speed`
        # in a direction, and turns at a yaw rate in [-yaw_rate, yaw_rate],
        # both drawn from the scenario seed; it bounces off the walls, the
        # other obstacles and the target's clearance disc.
        speed: 0.0                  # m/s, speed of every obstacle
        yaw_rate: 0.0               # rad/s, largest yaw rate of an obstacle
      target:
        radius: 0.1                 # m, target disc radius
        clearance: 0.3              # m, smallest distance from the disc's edge to an obstacle or wall (the target stands in free space)
        colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }   # 1 (each component in [0, 1]), red
      episode:
        target_reached_distance: 0.15   # m, robot centre to target centre distance that counts as reached
        timeout: 60.0                   # s, episode length before it ends as timed out
        min_start_target_distance: 1.5  # m, smallest start-to-target distance of a generated scenario
        start_clearance: 0.1            # m, smallest distance from the start footprint to an obstacle or wall
        placement_attempts: 1000        # count, random tries per obstacle, target and start before giving up
      physics:
        dt: 0.001                   # s, physics step
