# Parameters of the brain node (ROS 2 parameter file: `--params-file config/brain.yaml`).
brain:
  ros__parameters:
    robot: turtlebot3_burger        # robot profile (config/robots/NAME.yaml): turtlebot3_burger, epuck2, rosbot2
    # --- The node (crate snn-nav-brain-node) ---------------------------------
    # lockstep: one control period per complete sensor frame (same stamp), as
    # fast as it computes; realtime: one period per control_period of wall time.
    time_mode: lockstep
    use_sim_time: false             # bool, realtime: stamps and the control tick follow /clock instead of the wall clock
    phase: train                    # train (learn, babble) or test (frozen, background noise); also topic ~/phase
    seed: 1                         # seed of the network and of exploration
    control_period: 0.01            # s, must equal encoding.period_ms
    sensor_timeout: 0.5             # s (wall), a silent sensor stops the robot and pauses learning
    require_reward: true            # bool, lockstep: wait for the reward of each frame too
    lockstep_grace: 0.1             # s (wall), lockstep: a frame missing sensor messages this long is completed from held readings (encoding.hold_periods)
    state_file: ""                  # path: load at start if it exists, save on shutdown ("": neither)
    spike_raster_period: 0.0        # s (simulated), window of each ~/spike_raster image (sensor_msgs/Image, a row per neuron, a column per period; 0: not published; snn-nav run --record/--live: 1 s)
    record: ""                      # path of an MCAP file recording what this node publishes ("": none; snn-nav run has --record)
    checkpoint:
      dir: ""                       # directory of periodic checkpoints ("": none)
      interval: 60.0                # s (simulated in lockstep), between checkpoints
      keep: 3                       # count, checkpoints kept
    group_weights_period: 1.0       # s (simulated), between ~/group_weights messages
    record_raster_seconds: 0.0      # s (simulated), spike raster recorded at each phase start for figures (0 = off)
    cmd_vel_type: twist             # twist (e-puck, TurtleBot3 Humble drivers) or twist_stamped (Jazzy's diff_drive_controller, TurtleBot3 and Webots e-puck on Jazzy)
    base_frame: base_link           # frame id of a TwistStamped command
    sensor_qos:                     # QoS of the four sensor subscriptions
      reliability: best_effort      # best_effort (matches every writer) or reliable (matches only reliable writers)
      depth: 5                      # count, history kept per topic
    # --- The brain (crate snn-nav-brain, struct BrainConfig) -----------------
    groups:                         # network group names the brain drives and reads
      target_left: tarL
      target_right: tarR
      obstacle_left: obsL
      obstacle_right: obsR
      motor_left: ML
      motor_right: MR
    encoding:
      period_ms: 10                 # ms, sensors encoded and a command decoded once per period (paper: 10 ms)
      target:
        colour: [0.9, 0.1, 0.1]     # the target's colour [r, g, b] as the colour sensors report it
        colour_tolerance: 0.2       # 1, largest per-channel difference still read as the target
        current_seen: 6.0           # current into each target neuron when the target is seen at all
        current_per_intensity: 30.0 # extra current per unit of colour intensity (intensity is in [0, 1])
      obstacle:
        near: 0.15                  # m, ultrasonic range at or below which the drive is full
        far: 0.8                    # m, range at or beyond which there is no drive (linear in between)
        current_max: 20.0           # current into each obstacle neuron at full drive
      sensory_noise_std: 2.0        # per-ms Gaussian noise std on every sensory neuron (desynchronises them)
      hold_periods: 5               # periods a lost sensor message is replaced by its channel's last reading (0 = never; past it the robot stops)
    decoding:
      base_speed: 0.2               # m/s, forward speed (TurtleBot3 Burger: 0.22 max): the network steers
      turn_gain: 20.0               # rad/s per unit of smoothed (MR - ML) spikes per neuron per period
      max_angular: 1.5              # rad/s, largest commanded turn rate
      smoothing: 0.3                # (0, 1], exponential smoothing of the spike difference per period
      # Speed governor (a collision monitor): the forward speed is scaled
      # down linearly when the nearest ultrasonic range is below slow_range,
      # to 0 at stop_range. It never turns; every baseline runs behind it too.
      slow_range: 0.6               # m
      stop_range: 0.2               # m
      # The robot's limits (TurtleBot3 Burger; keep equal to the simulator's
      # robot section): a command beyond any is scaled down as a whole,
      # keeping its turning radius, so the robot's driver never has to clamp.
      limits:
        max_linear: 0.22            # m/s, the driver's largest forward speed
        max_angular: 2.84           # rad/s, the driver's largest turn rate
        wheel_radius: 0.033         # m
        axle_length: 0.160          # m, distance between the wheels
        max_wheel_speed: 6.67       # rad/s, either direction
    exploration:
      motor_bias: 3.0               # constant current into every motor neuron (both phases)
      train:                        # motor babbling, so the robot tries turns
        group_std: 6.0              # std of the random extra current per motor group, redrawn every hold_ms
        hold_ms: 150                # ms a group draw is held (150 chosen on validation seeds, see docs/experiments.md)
        neuron_std: 2.0             # per-ms Gaussian noise std on each motor neuron
      test:                         # background currents: the same law on both sides, no left/right bias
        group_std: 3.0              # (3.0 chosen on validation seeds, see docs/experiments.md)
        hold_ms: 300                # ms (300 chosen on validation seeds, see docs/experiments.md)
        neuron_std: 2.0
    learning:
      reward_scale: 1.0             # multiplies every reward before it enters dopamine
      baseline_tau: 20.0            # s, running mean of the reward subtracted before dopamine (reward prediction error; 0 = off)
    # The spiking network (crates/spiking, NetworkConfig). Paper: Abubaker et al. 2023, Tables 1-3.
    network:
      # Populations of Izhikevich neurons, by name (numbered in name order).
      populations:
        motor:
          size: 200                  # neurons (paper: 200 motor neurons)
          izhikevich:
            a: 0.02                  # 1/ms, time scale of the recovery variable u (Table 1)
            b: 0.2                   # dimensionless, sensitivity of u to v (Table 1)
            c: -65.0                 # mV, after-spike reset of v (Table 1)
            d: 8.0                   # mV/ms, after-spike increment of u (Table 1)
          v_init: -65.0              # mV, initial membrane potential (u starts at b * v_init)
          group_names: [ML, MR]      # names of the groups, in neuron order: left motor, right motor
          group_sizes: [100, 100]    # neurons per group, parallel to group_names; sum = size
        sensory:
          size: 100                  # neurons (paper: 100 sensory neurons)
          izhikevich:
            a: 0.02                  # 1/ms, time scale of the recovery variable u (Table 1)
            b: 0.2                   # dimensionless, sensitivity of u to v (Table 1)
            c: -65.0                 # mV, after-spike reset of v (Table 1)
            d: 8.0                   # mV/ms, after-spike increment of u (Table 1)
          v_init: -65.0              # mV, initial membrane potential (u starts at b * v_init)
          group_names: [tarL, tarR, obsL, obsR]  # target-left, target-right, obstacle-left, obstacle-right
          group_sizes: [25, 25, 25, 25]          # neurons per group, parallel to group_names; sum = size
      # Synaptic projections, by name.
      projections:
        sensory_to_motor:
          pre: sensory               # presynaptic population name
          post: motor                # postsynaptic population name
          connection_probability: 1.0  # probability in (0, 1] that a pair is connected; 1.0 = all-to-all (paper)
          w_init: 1.0                # dimensionless, initial weight of every synapse (Table 2)
          w_min: 0.0                 # dimensionless, lower weight bound
          w_max: 4.0                 # dimensionless, upper weight bound (Table 2: maximum synaptic weight)
          plastic: true              # bool, whether DA-STDP changes these weights
          gain: 4.0                  # current units per unit weight: a spike injects gain * w one step (1 ms) later
      # Dopamine-modulated STDP (Table 2).
      plasticity:
        trace_decay_per_ms: 0.99     # factor per 1 ms applied to every STDP trace
        trace_on_spike: set          # set (x = 1, nearest spike, the reference) or add (x += 1)
        normalization: none          # none (the paper's rule) or zero_sum (dopamine moves a sensory neuron's weight between the motor neurons, never all up or down together; what learning from the reward node needs, see README "Learning without ground truth"; dense engine, slower)
        a_plus: 1.0                  # dimensionless, LTP factor: post spike adds a_plus * x_pre to eligibility
        a_minus: -1.1                # dimensionless, LTD factor: pre spike adds a_minus * x_post to eligibility
        eligibility_decay: 0.95      # factor applied to eligibility after each weight update
        update_period_ms: 5          # ms between weight updates (w += rate * DA * eligibility)
      dopamine:
        decay_per_ms: 0.995          # factor per 1 ms applied to dopamine (Table 2)
        min: -1.0                    # dimensionless, lower bound of dopamine (punishment constant -1)
        max: 1.0                     # dimensionless, upper bound of dopamine (reward constant +1)
      learning_rate: 0.002           # dimensionless, w += learning_rate * DA * eligibility (1 = the reference; 0.002 chosen on validation seeds, see docs/experiments.md)
