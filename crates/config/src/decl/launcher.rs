//! The launcher's parameter declarations (`config/experiment.yaml`, node
//! `launcher`): the experiment `Protocol`, the baselines, checkpoints and
//! the DDS run. Ranges and constraints are those of
//! `LauncherParams::validate`, `Protocol::validate` and
//! `QLearningConfig::validate`.

use crate::decl::{Declaration as D, ParamType as T};

/// Every parameter of the launcher.
pub(crate) static DECLARATIONS: &[D] = &[
    super::ROBOT,
    // --- The protocol ------------------------------------------------------
    D::new(
        "protocol.train.sim_seconds",
        T::Double,
        "s",
        "Training budget in simulated time",
    )
    .constraints(">= 0"),
    D::new(
        "protocol.train.scenario_seed",
        T::Integer,
        "",
        "Seed of the training scenarios",
    )
    .constraints("!= protocol.test.scenario_seed"),
    D::new(
        "protocol.train.teacher",
        T::String,
        "",
        "Where the training reward comes from: ground_truth (the simulator's rule on true distances) or sensors (the reward node's rule on the robot's own readings, as on a real robot)",
    )
    .constraints("one of: ground_truth, sensors"),
    D::new(
        "protocol.test.episodes",
        T::Integer,
        "",
        "Testing episodes, with frozen weights",
    ),
    D::new(
        "protocol.test.scenario_seed",
        T::Integer,
        "",
        "Seed of the testing scenarios (never seen in training)",
    )
    .constraints("!= protocol.train.scenario_seed"),
    D::new(
        "protocol.test.timeout",
        T::Double,
        "s",
        "Testing episode length before it ends as timed out (0: the world's episode.timeout, as in training)",
    )
    .constraints(">= 0"),
    D::new(
        "protocol.record.trajectory_every",
        T::Integer,
        "",
        "Control periods between recorded poses (0: no trajectories)",
    ),
    D::new(
        "protocol.record.weights_every",
        T::Double,
        "s",
        "Simulated time between group-mean-weight samples",
    )
    .constraints("> 0"),
    D::new(
        "protocol.record.raster_seconds",
        T::Double,
        "s",
        "Spike raster recorded at the start of each phase, in simulated time (0: none)",
    )
    .constraints(">= 0"),
    // --- The launcher ------------------------------------------------------
    D::new(
        "seed",
        T::Integer,
        "",
        "Seed of the brain (network and exploration)",
    ),
    D::new(
        "obstacles",
        T::Integer,
        "",
        "Obstacles per scenario; replaces the simulator's world.obstacles.count",
    )
    .constraints("<= 1000 (checked as world.obstacles.count when the experiment's parameters are loaded)"),
    D::new(
        "checkpoint.every_episodes",
        T::Integer,
        "",
        "Training episodes between checkpoints of snn-nav experiment --checkpoint-dir (0: off)",
    ),
    D::new(
        "checkpoint.every_sim_seconds",
        T::Double,
        "s",
        "Simulated training time between checkpoints of snn-nav experiment --checkpoint-dir (0: off; either rule makes one due)",
    )
    .constraints(">= 0"),
    D::new(
        "checkpoint.keep",
        T::Integer,
        "",
        "Newest checkpoints kept (a value below 2 is taken as 2)",
    ),
    D::new(
        "dds.single_core",
        T::Bool,
        "",
        "Run every thread of snn-nav run's lockstep experiment on one CPU (the chain of hand-offs is serial)",
    ),
    // --- Baselines ---------------------------------------------------------
    D::new(
        "baselines.braitenberg.target_gain",
        T::Double,
        "rad/s",
        "Braitenberg vehicle: turn rate per unit of target drive difference (left - right)",
    ),
    D::new(
        "baselines.braitenberg.obstacle_gain",
        T::Double,
        "rad/s",
        "Braitenberg vehicle: turn rate per unit of obstacle drive difference (right - left)",
    ),
    D::new(
        "baselines.braitenberg.noise_std",
        T::Double,
        "rad/s",
        "Braitenberg vehicle: std of the steps of its random turn-rate walk (exploration)",
    ),
    D::new(
        "baselines.braitenberg.noise_decay",
        T::Double,
        "1",
        "Braitenberg vehicle: per-period decay factor of that walk",
    ),
    D::new(
        "baselines.qlearning.decision_periods",
        T::Integer,
        "",
        "Q-learning: control periods per decision",
    )
    .constraints("> 0"),
    D::new(
        "baselines.qlearning.actions",
        T::Integer,
        "",
        "Q-learning: turn-rate actions, evenly spaced in [-decoding.max_angular, decoding.max_angular]",
    )
    .constraints(">= 2"),
    D::new(
        "baselines.qlearning.alpha",
        T::Double,
        "1",
        "Q-learning: learning rate",
    )
    .range(0.0, 1.0)
    .constraints("> 0"),
    D::new(
        "baselines.qlearning.gamma",
        T::Double,
        "1",
        "Q-learning: discount per decision",
    )
    .range(0.0, 1.0)
    .constraints("< 1"),
    D::new(
        "baselines.qlearning.epsilon",
        T::Double,
        "1",
        "Q-learning: exploration probability in training",
    )
    .range(0.0, 1.0),
    D::new(
        "baselines.qlearning.ahead_margin",
        T::Double,
        "1",
        "Q-learning: target drives (normalised to [0, 1]) at most this far apart read as ahead",
    )
    .range(0.0, 1.0),
    D::new(
        "baselines.qlearning.near_level",
        T::Double,
        "1",
        "Q-learning: obstacle drive (normalised to [0, 1]) at or above which a side reads as near",
    )
    .range(0.0, 1.0),
];
