# Reward node parameters (ROS 2 parameter-file format). The reward node
# stands in for the simulator's ground-truth reward on a real robot: it
# judges the paper's rule from the robot's own sensors (crate
# snn-nav-reward, struct SensorRewardConfig).
reward:
  ros__parameters:
    robot: turtlebot3_burger        # robot profile (config/robots/NAME.yaml): turtlebot3_burger, epuck2, rosbot2
    # lockstep: judge each frame once its four readings (same stamp) are in;
    # realtime: judge the latest readings every control period.
    time_mode: lockstep
    use_sim_time: false             # bool, realtime: stamps and the judging tick follow /clock instead of the wall clock
    control_period: 0.01            # s, realtime judging period
    sensor_timeout: 0.5             # s (wall), realtime: judge nothing while a sensor is silent this long
    frame_id: base_link             # frame of the published reward
    sensor_qos:                     # QoS of the four sensor subscriptions
      reliability: best_effort      # best_effort (matches every writer) or reliable (matches only reliable writers)
      depth: 5                      # count, history kept per topic
    rule:
      target_colour: { r: 0.9, g: 0.1, b: 0.1, a: 1.0 }   # the target's colour as the colour sensors report it
      colour_tolerance: 0.2         # 1, largest per-channel difference still read as the target
      reached_intensity: 0.3        # 1, both colour sensors at or above this: target error below threshold (about 0.3 m, target ahead)
      target_reached: 1.0           # 1, reward when reached (once until the target is lost)
      collision_range: 0.03         # m, an ultrasonic range below this is a collision
      collision: -1.0               # 1, punishment on collision (once until the range clears)
      near_obstacle:
        distance: 0.25              # m, ultrasonic range below which getting closer is punished
        gain: 10.0                  # 1/m, punishment per metre approached inside that distance
      intensity_gain: 2.0           # 1, reward per unit of summed target intensity gained
