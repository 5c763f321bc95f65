# The experiment (crate snn-nav-experiment, struct Protocol) and the
# launcher that runs it: `snn-nav run` over DDS, `snn-nav experiment`
# in-process, `snn-nav sweep` over many seeds. ROS 2 parameter-file format.
launcher:
  ros__parameters:
    robot: turtlebot3_burger        # robot profile (config/robots/NAME.yaml): turtlebot3_burger, epuck2, rosbot2
    protocol:
      train:
        sim_seconds: 1000.0         # s (simulated), training budget (the paper: 1000 simulated seconds)
        scenario_seed: 1001         # seed of the training scenarios
        teacher: ground_truth       # training reward: ground_truth (the simulator's rule on true distances) or sensors (the reward node's rule, config/reward.yaml, on the robot's own readings, as on a real robot)
      test:
        episodes: 100               # count, testing episodes with frozen weights (the paper: 100)
        scenario_seed: 2002         # seed of the testing scenarios (never seen in training)
        timeout: 0.0                # s, testing episode length before it times out (0: the world's episode.timeout, 60 s, as in training; the paper's episodes end only by reaching or colliding: 300 s comes close, see docs/experiments.md)
      record:
        trajectory_every: 10        # control periods between recorded poses (10 = every 0.1 s)
        weights_every: 1.0          # s (simulated), between group-mean-weight samples (Figure 9)
        raster_seconds: 2.0         # s (simulated), spike raster at the start of each phase (Figures 6C, 7C)
    seed: 1                         # seed of the brain (network and exploration)
    obstacles: 3                    # count, obstacles per scenario (overrides world.obstacles.count)
    # Training checkpoints of `snn-nav experiment --checkpoint-dir DIR` (taken at
    # training episode starts; `--resume` goes on from the newest good one).
    checkpoint:
      every_episodes: 10            # count, training episodes between checkpoints (0 = off; --checkpoint-every-episodes)
      every_sim_seconds: 0.0        # s (simulated), training time between checkpoints (0 = off); either one makes one due
      keep: 3                       # count, newest checkpoints kept (at least 2, so a torn newest one has a predecessor)
    # How `snn-nav run` runs the nodes over DDS.
    dds:
      single_core: true             # bool, every thread of the lockstep experiment (both nodes' DDS participants, the runtime) on one CPU: the chain is serial, and cross-core wake-ups cost more than they give (README, "Benchmarks and long runs")
    # Baselines on the same scenarios (crate snn-nav-experiment).
    baselines:
      braitenberg:                  # hand-wired vehicle through the brain's encoding and decoding
        target_gain: 4.0            # rad/s per unit of target drive difference (left - right)
        obstacle_gain: 1.0          # rad/s per unit of obstacle drive difference (right - left)
        noise_std: 0.25             # rad/s, std of the steps of its random turn-rate walk (exploration)
        noise_decay: 0.98           # 1, per-period decay of that walk
      qlearning:                    # tabular Q-learning on the same sensors and reward
        decision_periods: 10        # control periods per decision (100 ms)
        actions: 5                  # turn rates evenly spaced in [-max_angular, max_angular]
        alpha: 0.1                  # learning rate
        gamma: 0.95                 # discount per decision
        epsilon: 0.1                # exploration in training
        ahead_margin: 0.1           # target drives closer than this read as "ahead"
        near_level: 0.5             # obstacle drive at or above which a side is "near"
