//! The brain node's parameter declarations (`config/brain.yaml`): the
//! node's own settings and the embedded `BrainConfig` (groups, encoding,
//! decoding, exploration, learning, network). Ranges and constraints are
//! those of `BrainParams::validate`, `BrainConfig::validate` and
//! `NetworkConfig::validate`.

use crate::decl::{Declaration as D, ParamType as T};

/// Every parameter of the brain node.
pub(crate) static DECLARATIONS: &[D] = &[
    super::ROBOT,
    // --- The node's own settings -------------------------------------------
    D::new(
        "time_mode",
        T::String,
        "",
        "How the node paces itself: lockstep (one period per complete sensor frame) or realtime (one period per control_period of wall time)",
    )
    .constraints("one of: lockstep, realtime"),
    D::new(
        "use_sim_time",
        T::Bool,
        "",
        "Realtime: the stamps of what the node publishes and its control tick follow /clock (rosgraph_msgs/Clock) instead of the wall clock; lockstep already runs on the frames' simulated stamps",
    ),
    D::new(
        "phase",
        T::String,
        "",
        "Starting phase: train (weights learn, motor babbling) or test (weights frozen, background noise); also set through topic ~/phase",
    )
    .constraints("one of: train, test")
    .dynamic(),
    D::new("seed", T::Integer, "", "Seed of the network and of exploration"),
    D::new(
        "control_period",
        T::Double,
        "s",
        "Control period (the pace in realtime mode)",
    )
    .constraints("> 0; must equal encoding.period_ms / 1000 (rounded to the ms)"),
    D::new(
        "sensor_timeout",
        T::Double,
        "s",
        "A sensor silent this long (wall time) stops the robot and pauses learning until it returns",
    )
    .constraints("> 0"),
    D::new(
        "require_reward",
        T::Bool,
        "",
        "Lockstep: a frame is complete only with its reward message too",
    ),
    D::new(
        "lockstep_grace",
        T::Double,
        "s",
        "Lockstep: a frame still missing sensor messages this long (wall time) after its first part arrived is completed from held readings (encoding.hold_periods)",
    )
    .constraints("> 0"),
    D::new(
        "state_file",
        T::String,
        "",
        "File the network is loaded from at start (if it exists) and saved to on shutdown; empty: neither",
    ),
    D::new(
        "record",
        T::String,
        "",
        "MCAP file (ROS 2 message encoding) that records every message this node publishes, as it publishes it; empty: none (snn-nav run has --record)",
    ),
    D::new(
        "spike_raster_period",
        T::Double,
        "s",
        "Window of each ~/spike_raster image (sensor_msgs/Image mono8: a row per neuron in group order, a column per control period, white where it spiked), in simulated time; 0: not published",
    )
    .constraints(">= 0"),
    D::new(
        "checkpoint.dir",
        T::String,
        "",
        "Directory of periodic checkpoints; empty: none",
    ),
    D::new(
        "checkpoint.interval",
        T::Double,
        "s",
        "Time between checkpoints (simulated in lockstep, wall in realtime)",
    )
    .constraints("> 0"),
    D::new(
        "checkpoint.keep",
        T::Integer,
        "",
        "Checkpoints kept (a value below 2 is taken as 2)",
    ),
    D::new(
        "group_weights_period",
        T::Double,
        "s",
        "Simulated time between ~/group_weights messages",
    )
    .constraints("> 0"),
    D::new(
        "record_raster_seconds",
        T::Double,
        "s",
        "Spike raster recorded at each phase start for the figures, in simulated time (0: none)",
    )
    .constraints(">= 0"),
    D::new(
        "cmd_vel_type",
        T::String,
        "",
        "Message type published on cmd_vel: twist (geometry_msgs/msg/Twist: e-puck, TurtleBot3 Humble drivers) or twist_stamped (TwistStamped, stamped with the sensor frame it answers: Jazzy's diff_drive_controller)",
    )
    .constraints("one of: twist, twist_stamped"),
    D::new(
        "base_frame",
        T::String,
        "",
        "Frame id of a TwistStamped command (the robot's body frame, REP-105)",
    ),
    super::SENSOR_QOS_RELIABILITY,
    super::SENSOR_QOS_DEPTH,
    // --- Groups ------------------------------------------------------------
    D::new(
        "groups.target_left",
        T::String,
        "",
        "Network group driven by the target seen on the left",
    )
    .constraints("names a group of the network (checked when the brain is built)"),
    D::new(
        "groups.target_right",
        T::String,
        "",
        "Network group driven by the target seen on the right",
    )
    .constraints("names a group of the network (checked when the brain is built)"),
    D::new(
        "groups.obstacle_left",
        T::String,
        "",
        "Network group driven by an obstacle on the left",
    )
    .constraints("names a group of the network (checked when the brain is built)"),
    D::new(
        "groups.obstacle_right",
        T::String,
        "",
        "Network group driven by an obstacle on the right",
    )
    .constraints("names a group of the network (checked when the brain is built)"),
    D::new(
        "groups.motor_left",
        T::String,
        "",
        "Network group read as the left motor (ML)",
    )
    .constraints("names a group of the network (checked when the brain is built)"),
    D::new(
        "groups.motor_right",
        T::String,
        "",
        "Network group read as the right motor (MR)",
    )
    .constraints("names a group of the network (checked when the brain is built)"),
    // --- Encoding ----------------------------------------------------------
    D::new(
        "encoding.period_ms",
        T::Integer,
        "ms",
        "Control period in 1 ms network steps: the sensors are encoded and a command decoded once per period",
    )
    .constraints("> 0"),
    D::new(
        "encoding.target.colour",
        T::DoubleArray,
        "1",
        "The target's colour [r, g, b] as the colour sensors report it",
    )
    .range(0.0, 1.0)
    .constraints("3 elements"),
    D::new(
        "encoding.target.colour_tolerance",
        T::Double,
        "1",
        "Largest per-channel colour difference still read as the target",
    )
    .constraints(">= 0"),
    D::new(
        "encoding.target.current_seen",
        T::Double,
        "mV/ms",
        "Current into each target neuron when the target is seen at all",
    )
    .constraints(">= 0"),
    D::new(
        "encoding.target.current_per_intensity",
        T::Double,
        "mV/ms",
        "Extra current into each target neuron per unit of colour intensity (intensity is in [0, 1])",
    )
    .constraints(">= 0"),
    D::new(
        "encoding.obstacle.near",
        T::Double,
        "m",
        "Ultrasonic range at or below which the obstacle drive is full",
    )
    .constraints(">= 0"),
    D::new(
        "encoding.obstacle.far",
        T::Double,
        "m",
        "Ultrasonic range at or beyond which there is no obstacle drive (linear in between)",
    )
    .constraints("> encoding.obstacle.near"),
    D::new(
        "encoding.obstacle.current_max",
        T::Double,
        "mV/ms",
        "Current into each obstacle neuron at full drive",
    )
    .constraints(">= 0"),
    D::new(
        "encoding.sensory_noise_std",
        T::Double,
        "mV/ms",
        "Std of the Gaussian current noise drawn every ms for each sensory neuron (desynchronises them)",
    )
    .constraints(">= 0"),
    D::new(
        "encoding.hold_periods",
        T::Integer,
        "",
        "Periods a lost sensor message is replaced by its channel's last reading (0: never); past them the robot stops",
    )
    .range(0.0, 1000.0),
    // --- Decoding ----------------------------------------------------------
    D::new(
        "decoding.base_speed",
        T::Double,
        "m/s",
        "Forward speed before the speed governor (the network only steers)",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "decoding.turn_gain",
        T::Double,
        "rad/s",
        "Turn rate per unit of smoothed (MR - ML) spikes per neuron per period",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "decoding.max_angular",
        T::Double,
        "rad/s",
        "Largest commanded turn rate",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "decoding.smoothing",
        T::Double,
        "1",
        "Exponential smoothing factor of the spike difference per period (1: the last period alone)",
    )
    .range(0.0, 1.0)
    .constraints("> 0")
    .dynamic(),
    D::new(
        "decoding.slow_range",
        T::Double,
        "m",
        "Speed governor: below this nearest ultrasonic range the forward speed is scaled down linearly",
    )
    .constraints("> decoding.stop_range")
    .dynamic(),
    D::new(
        "decoding.stop_range",
        T::Double,
        "m",
        "Speed governor: nearest ultrasonic range at which the forward speed reaches 0 (turning is never limited)",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "decoding.limits.max_linear",
        T::Double,
        "m/s",
        "The robot's largest forward or backward speed; a command beyond any limit is scaled down as a whole (turning radius kept)",
    )
    .constraints("> 0"),
    D::new(
        "decoding.limits.max_angular",
        T::Double,
        "rad/s",
        "The robot's largest turn rate",
    )
    .constraints("> 0"),
    D::new(
        "decoding.limits.wheel_radius",
        T::Double,
        "m",
        "The robot's wheel radius, to turn a command into wheel speeds",
    )
    .constraints("> 0"),
    D::new(
        "decoding.limits.axle_length",
        T::Double,
        "m",
        "The robot's distance between its wheels",
    )
    .constraints("> 0"),
    D::new(
        "decoding.limits.max_wheel_speed",
        T::Double,
        "rad/s",
        "The robot's largest wheel angular speed, either direction",
    )
    .constraints("> 0"),
    // --- Exploration -------------------------------------------------------
    D::new(
        "exploration.motor_bias",
        T::Double,
        "mV/ms",
        "Constant current into every motor neuron, in both phases",
    )
    .constraints("finite")
    .dynamic(),
    D::new(
        "exploration.train.group_std",
        T::Double,
        "mV/ms",
        "Training (motor babbling): std of the random extra current of each motor group, redrawn every hold_ms",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "exploration.train.hold_ms",
        T::Integer,
        "ms",
        "Training: how long a motor group's random current is held",
    )
    .constraints("> 0")
    .dynamic(),
    D::new(
        "exploration.train.neuron_std",
        T::Double,
        "mV/ms",
        "Training: std of the Gaussian current noise drawn every ms for each motor neuron",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "exploration.test.group_std",
        T::Double,
        "mV/ms",
        "Testing (background currents, the same law on both sides): std of the random extra current of each motor group, redrawn every hold_ms",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "exploration.test.hold_ms",
        T::Integer,
        "ms",
        "Testing: how long a motor group's random current is held",
    )
    .constraints("> 0")
    .dynamic(),
    D::new(
        "exploration.test.neuron_std",
        T::Double,
        "mV/ms",
        "Testing: std of the Gaussian current noise drawn every ms for each motor neuron",
    )
    .constraints(">= 0")
    .dynamic(),
    // --- Learning ----------------------------------------------------------
    D::new(
        "learning.reward_scale",
        T::Double,
        "1",
        "Factor applied to every reward before it enters dopamine",
    )
    .constraints(">= 0")
    .dynamic(),
    D::new(
        "learning.baseline_tau",
        T::Double,
        "s",
        "Time constant of the running reward mean subtracted before dopamine, so that dopamine signals reward prediction error (0: off)",
    )
    .constraints(">= 0"),
    // --- The network: populations (keyed by name) --------------------------
    D::new(
        "network.populations.*.size",
        T::Integer,
        "",
        "Neurons in the population",
    )
    .range(1.0, 1_048_576.0),
    D::new(
        "network.populations.*.izhikevich.a",
        T::Double,
        "1/ms",
        "Izhikevich a: time scale of the recovery variable u",
    )
    .constraints("finite"),
    D::new(
        "network.populations.*.izhikevich.b",
        T::Double,
        "1",
        "Izhikevich b: sensitivity of u to the membrane potential v",
    )
    .constraints("finite"),
    D::new(
        "network.populations.*.izhikevich.c",
        T::Double,
        "mV",
        "Izhikevich c: after-spike reset of v",
    )
    .constraints("finite"),
    D::new(
        "network.populations.*.izhikevich.d",
        T::Double,
        "mV/ms",
        "Izhikevich d: after-spike increment of u",
    )
    .constraints("finite"),
    D::new(
        "network.populations.*.v_init",
        T::Double,
        "mV",
        "Initial membrane potential (u starts at b × v_init)",
    )
    .constraints("< 30 (the spike threshold)"),
    D::new(
        "network.populations.*.group_names",
        T::StringArray,
        "",
        "Names of the population's groups, in neuron order",
    )
    .constraints("at least one; each non-empty and unique across the network"),
    D::new(
        "network.populations.*.group_sizes",
        T::IntegerArray,
        "",
        "Neurons per group, parallel to group_names",
    )
    .constraints("each > 0; as many as group_names; sum = size"),
    // --- The network: projections (keyed by name) --------------------------
    D::new(
        "network.projections.*.pre",
        T::String,
        "",
        "Presynaptic population",
    )
    .constraints("names a population; size(pre) × size(post) <= 134217728"),
    D::new(
        "network.projections.*.post",
        T::String,
        "",
        "Postsynaptic population",
    )
    .constraints("names a population"),
    D::new(
        "network.projections.*.connection_probability",
        T::Double,
        "1",
        "Probability that a pre/post pair is connected (1: all-to-all; below 1 the pairs are drawn once from the seed)",
    )
    .range(0.0, 1.0)
    .constraints("> 0"),
    D::new(
        "network.projections.*.w_init",
        T::Double,
        "1",
        "Initial weight of every synapse",
    )
    .constraints("in [w_min, w_max]"),
    D::new(
        "network.projections.*.w_min",
        T::Double,
        "1",
        "Lower weight bound",
    )
    .constraints(">= 0; <= w_max"),
    D::new(
        "network.projections.*.w_max",
        T::Double,
        "1",
        "Upper weight bound",
    )
    .constraints(">= w_min; abs(gain × w_max) <= 1000000"),
    D::new(
        "network.projections.*.plastic",
        T::Bool,
        "",
        "Whether DA-STDP changes these weights",
    ),
    D::new(
        "network.projections.*.gain",
        T::Double,
        "mV/ms",
        "Current a presynaptic spike injects per unit weight, one 1 ms step later",
    )
    .constraints("finite; abs(gain × w_max) <= 1000000"),
    // --- The network: DA-STDP and dopamine ---------------------------------
    D::new(
        "network.plasticity.trace_decay_per_ms",
        T::Double,
        "1",
        "Factor applied to every STDP trace each 1 ms step",
    )
    .range(0.0, 1.0)
    .constraints("> 0"),
    D::new(
        "network.plasticity.trace_on_spike",
        T::String,
        "",
        "What a spike does to its neuron's STDP trace: set (x = 1, nearest spike, the reference) or add (x += 1)",
    )
    .constraints("one of: set, add"),
    D::new(
        "network.plasticity.normalization",
        T::String,
        "",
        "How a weight update shares dopamine's change among one presynaptic neuron's synapses: none (each on its own, the paper's rule) or zero_sum (the neuron's mean eligibility subtracted first, so that dopamine moves its weight between motor neurons instead of raising or lowering all of them; the dense engine, slower)",
    )
    .constraints("one of: none, zero_sum"),
    D::new(
        "network.plasticity.a_plus",
        T::Double,
        "1",
        "LTP factor: a post spike adds a_plus × x_pre to the eligibility",
    )
    .constraints("finite"),
    D::new(
        "network.plasticity.a_minus",
        T::Double,
        "1",
        "LTD factor: a pre spike adds a_minus × x_post to the eligibility",
    )
    .constraints("finite"),
    D::new(
        "network.plasticity.eligibility_decay",
        T::Double,
        "1",
        "Factor applied to every eligibility after each weight update",
    )
    .range(1e-6, 1.0),
    D::new(
        "network.plasticity.update_period_ms",
        T::Integer,
        "ms",
        "Time between weight updates (w += learning_rate × DA × eligibility)",
    )
    .range(1.0, 1_000_000.0),
    D::new(
        "network.dopamine.decay_per_ms",
        T::Double,
        "1",
        "Factor applied to dopamine each 1 ms step",
    )
    .range(0.0, 1.0)
    .constraints("> 0"),
    D::new(
        "network.dopamine.min",
        T::Double,
        "1",
        "Lower bound of dopamine (the punishment constant)",
    )
    .constraints("<= 0"),
    D::new(
        "network.dopamine.max",
        T::Double,
        "1",
        "Upper bound of dopamine (the reward constant)",
    )
    .constraints(">= 0"),
    D::new(
        "network.learning_rate",
        T::Double,
        "1",
        "Learning rate at start-up: w += learning_rate × DA × eligibility (1: the reference)",
    )
    .constraints(">= 0"),
];
