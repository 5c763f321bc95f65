# Parameters of the brain node (ROS 2 parameter file: `--params-file config/brain.yaml`).
brain:
  ros__parameters:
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
          gain: 1.0                  # current units per unit weight: a spike injects gain * w one step (1 ms) later
      # Dopamine-modulated STDP (Table 2).
      plasticity:
        trace_decay_per_ms: 0.99     # factor per 1 ms applied to every STDP trace
        trace_on_spike: set          # set (x = 1, nearest spike, the reference) or add (x += 1)
        a_plus: 1.0                  # dimensionless, LTP factor: post spike adds a_plus * x_pre to eligibility
        a_minus: -1.1                # dimensionless, LTD factor: pre spike adds a_minus * x_post to eligibility
        eligibility_decay: 0.95      # factor applied to eligibility after each weight update
        update_period_ms: 5          # ms between weight updates (w += rate * DA * eligibility)
      dopamine:
        decay_per_ms: 0.995          # factor per 1 ms applied to dopamine (Table 2)
        min: -1.0                    # dimensionless, lower bound of dopamine (punishment constant -1)
        max: 1.0                     # dimensionless, upper bound of dopamine (reward constant +1)
      learning_rate: 1.0             # dimensionless, w += learning_rate * DA * eligibility (1 = the reference)
