//! The robot's brain as a pure library (no DDS, no I/O, deterministic from
//! a seed).
//!
//! Once per control period (10 ms, the paper's encoding period) the brain
//! [`tick`](Brain::tick)s:
//!
//! 1. in training, the period's reward enters dopamine (`DA += reward_scale
//!    × r − baseline`, clamped to the network's dopamine bounds), where the
//!    optional baseline is the reward's running mean (time constant
//!    `learning.baseline_tau`), making dopamine a reward prediction error;
//! 2. the four sensor readings become constant currents into the four
//!    sensory groups ([`encode`]): the colour sensors drive `tarL`/`tarR`
//!    when they see the target's colour (more current the higher the
//!    intensity), the ultrasonic sensors drive `obsL`/`obsR` linearly from
//!    0 at `far` to full at `near`;
//! 3. exploration currents are set ([`config::ExplorationConfig`]): each
//!    motor group gets a random extra current redrawn every `hold_ms`, and
//!    each motor neuron per-ms noise; in training these are the paper's
//!    "motor babbling", in testing its "random background currents to
//!    neurons on both sides (no left/right bias)", each phase with its own
//!    amplitudes;
//! 4. the network runs for the period (1 ms steps), learning with DA-STDP in
//!    training and frozen in testing;
//! 5. the motor groups' spike counts become a command ([`decode`]): a turn
//!    rate proportional to the smoothed difference (MR − ML) of spikes per
//!    neuron (MR faster than ML turns left, counter-clockwise, as a right
//!    wheel faster than the left does), and a forward speed that is
//!    constant except for the speed governor ([`governor`]): like a
//!    robot's collision monitor, it scales the forward speed down when the
//!    nearest ultrasonic range falls below `slow_range`, to 0 at
//!    `stop_range`. The governor never turns: steering away is the
//!    network's to learn, and every baseline runs behind the same governor.
//!
//! The command answers the readings of the same period, one period late in
//! wall terms, as a real controller's would.

pub mod config;
pub mod hold;
pub mod record;
pub mod spike_image;
pub mod state;
pub mod trained;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use snn_nav_spiking::{GroupId, Learning, Network, Noise, PopulationId};

pub use config::{BrainConfig, BrainConfigError};
use config::{DecodingConfig, EncodingConfig, TargetEncoding};
pub use hold::{Filled, HoldState, SensorHold};

/// One colour sensor's reading, as `snn_nav_msgs/ColourReading` carries it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ColourSample {
    /// Red, in [0, 1].
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Alpha: 0 when nothing is seen.
    pub a: f32,
    /// Salience in [0, 1].
    pub intensity: f32,
}

/// One period's sensor readings (index 0 left, 1 right), in the units and
/// precision of their ROS messages (f32), so that a brain fed from DDS and
/// one fed in-process see the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorInput {
    /// Ultrasonic ranges (m); REP-117: +inf nothing in range, -inf too
    /// close. NaN is not allowed here: the caller drops invalid readings.
    pub range: [f32; 2],
    /// Colour readings.
    pub colour: [ColourSample; 2],
}

/// A wheel command as a body twist.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Action {
    /// m/s, forward.
    pub linear: f64,
    /// rad/s, counter-clockwise.
    pub angular: f64,
}

/// Training (learning, babbling) or testing (frozen, background noise).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Weights learn; motor babbling explores.
    Train,
    /// Weights frozen; unbiased background currents.
    Test,
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Phase::Train => "train",
            Phase::Test => "test",
        })
    }
}

impl std::str::FromStr for Phase {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "train" | "training" => Ok(Phase::Train),
            "test" | "testing" => Ok(Phase::Test),
            other => Err(format!("unknown phase {other:?} (expected train or test)")),
        }
    }
}

/// Why the brain cannot be built or fed.
#[derive(Debug, thiserror::Error)]
pub enum BrainError {
    /// The config is invalid.
    #[error(transparent)]
    Config(#[from] BrainConfigError),
    /// A configured group or population does not exist in the network.
    #[error("groups.{role}: the network has no group {name:?}")]
    NoSuchGroup {
        /// The role (`target_left`, ...).
        role: &'static str,
        /// The name looked for.
        name: String,
    },
    /// The network refused an input (a bug upstream: inputs are checked).
    #[error("network input: {0}")]
    Input(#[from] snn_nav_spiking::InputError),
    /// The network could not be built.
    #[error("network: {0}")]
    Network(#[from] snn_nav_spiking::ConfigError),
    /// A reading is not usable.
    #[error("bad sensor input: {0}")]
    BadInput(String),
    /// A saved brain state could not be read (see [`state`]).
    #[error("brain state: {0}")]
    State(String),
    /// A saved brain state's envelope is not a brain state of this version
    /// (another kind, version, truncated or corrupt bytes).
    #[error("brain state: {0}")]
    StateEnvelope(#[from] snn_nav_persist::EnvelopeError),
    /// A saved brain state's network does not decode or fit the config.
    #[error("brain state: {0}")]
    StateNetwork(#[from] snn_nav_spiking::StateError),
}

#[derive(Debug, Clone, Copy)]
struct Groups {
    tar: [GroupId; 2],
    obs: [GroupId; 2],
    motor: [GroupId; 2],
    motor_pop: PopulationId,
    sensory_pops: [PopulationId; 4],
    motor_size: [f64; 2],
}

/// Whether a colour reading reports the target: something seen, with a
/// positive intensity, in the target's colour within the tolerance.
pub fn is_target(c: &ColourSample, t: &TargetEncoding) -> bool {
    let tol = t.colour_tolerance;
    c.a > 0.0
        && c.intensity > 0.0
        && (c.r - t.colour[0]).abs() <= tol
        && (c.g - t.colour[1]).abs() <= tol
        && (c.b - t.colour[2]).abs() <= tol
}

/// Current into the target group of one side.
pub fn encode_target(c: &ColourSample, e: &EncodingConfig) -> f64 {
    let t = &e.target;
    if is_target(c, t) {
        t.current_seen + t.current_per_intensity * f64::from(c.intensity.clamp(0.0, 1.0))
    } else {
        0.0
    }
}

/// Current into the obstacle group of one side.
pub fn encode_obstacle(range: f32, e: &EncodingConfig) -> f64 {
    let o = &e.obstacle;
    let r = f64::from(range);
    let proximity = if r == f64::NEG_INFINITY || r <= o.near {
        1.0
    } else if r >= o.far {
        0.0
    } else {
        (o.far - r) / (o.far - o.near)
    };
    o.current_max * proximity
}

/// The speed governor's factor in [0, 1] for the nearest of the two
/// ultrasonic ranges (REP-117: +inf is far, -inf is touching).
pub fn governor(range: [f32; 2], c: &DecodingConfig) -> f64 {
    let nearest = range
        .iter()
        .map(|&r| {
            if r == f32::NEG_INFINITY {
                0.0
            } else {
                f64::from(r)
            }
        })
        .fold(f64::INFINITY, f64::min);
    ((nearest - c.stop_range) / (c.slow_range - c.stop_range)).clamp(0.0, 1.0)
}

/// The command for a turn rate before limiting (rad/s) and the ranges: the
/// governed base speed, the turn rate clamped to `max_angular`, then both
/// scaled down together if the robot could not follow (`limits`).
pub fn command(angular: f64, range: [f32; 2], c: &DecodingConfig) -> Action {
    let linear = c.base_speed * governor(range, c);
    let angular = angular.clamp(-c.max_angular, c.max_angular);
    let k = c.limits.scale(linear, angular);
    if k < 1.0 {
        Action {
            linear: linear * k,
            angular: angular * k,
        }
    } else {
        Action { linear, angular }
    }
}

/// The command for a smoothed spike difference `d` (MR − ML, spikes per
/// neuron per period) and the ranges.
pub fn decode(d: f64, range: [f32; 2], c: &DecodingConfig) -> Action {
    command(c.turn_gain * d, range, c)
}

/// The brain: network, encoder, exploration and decoder.
pub struct Brain {
    cfg: BrainConfig,
    net: Network,
    groups: Groups,
    phase: Phase,
    rng: Xoshiro256PlusPlus,
    babble: [f64; 2],
    babble_left_ms: u32,
    smoothed: f64,
    baseline: f64,
    last_counts: [u64; 2],
    ticks: u64,
    /// Scratch: the network's group spike counts of the last period.
    counts: Vec<u64>,
}

fn group(net: &Network, role: &'static str, name: &str) -> Result<GroupId, BrainError> {
    net.group(name).ok_or_else(|| BrainError::NoSuchGroup {
        role,
        name: name.to_owned(),
    })
}

impl Groups {
    /// The configured groups in `net`.
    fn find(cfg: &BrainConfig, net: &Network) -> Result<Self, BrainError> {
        let g = &cfg.groups;
        let tar = [
            group(net, "target_left", &g.target_left)?,
            group(net, "target_right", &g.target_right)?,
        ];
        let obs = [
            group(net, "obstacle_left", &g.obstacle_left)?,
            group(net, "obstacle_right", &g.obstacle_right)?,
        ];
        let motor = [
            group(net, "motor_left", &g.motor_left)?,
            group(net, "motor_right", &g.motor_right)?,
        ];
        let info = |g: GroupId| net.group_info(g).expect("group ids come from this network");
        Ok(Groups {
            tar,
            obs,
            motor,
            motor_pop: info(motor[0]).population,
            sensory_pops: [tar[0], tar[1], obs[0], obs[1]].map(|g| info(g).population),
            motor_size: motor.map(|g| info(g).len as f64),
        })
    }
}

impl Brain {
    /// A brain in the training phase, from a validated config.
    pub fn new(cfg: BrainConfig, seed: u64) -> Result<Self, BrainError> {
        cfg.validate()?;
        let net = Network::new(&cfg.network, seed)?;
        Self::with_network(cfg, net, seed)
    }

    /// A brain around an existing network (a loaded checkpoint, say).
    pub fn with_network(cfg: BrainConfig, net: Network, seed: u64) -> Result<Self, BrainError> {
        cfg.validate()?;
        let groups = Groups::find(&cfg, &net)?;
        // Babbling draws come from their own stream, apart from the
        // network's noise, so that changing one leaves the other alone.
        let rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0xb4bb_1e5e_ed00_0001);
        let mut b = Self {
            cfg,
            net,
            groups,
            phase: Phase::Train,
            rng,
            babble: [0.0; 2],
            babble_left_ms: 0,
            smoothed: 0.0,
            baseline: 0.0,
            last_counts: [0; 2],
            ticks: 0,
            counts: Vec::new(),
        };
        b.set_phase(Phase::Train)?;
        Ok(b)
    }

    /// Switches phase: training learns and babbles; testing freezes the
    /// weights and uses unbiased background noise.
    pub fn set_phase(&mut self, phase: Phase) -> Result<(), BrainError> {
        self.phase = phase;
        let std = self.phase_noise().neuron_std;
        let inp = BrainError::Input;
        self.net
            .set_noise(self.groups.motor_pop, Noise { mean: 0.0, std })
            .map_err(inp)?;
        let sensory_std = self.cfg.encoding.sensory_noise_std;
        for p in self.groups.sensory_pops {
            if p != self.groups.motor_pop {
                self.net
                    .set_noise(
                        p,
                        Noise {
                            mean: 0.0,
                            std: sensory_std,
                        },
                    )
                    .map_err(inp)?;
            }
        }
        match phase {
            Phase::Train => self
                .net
                .set_learning(Learning::On {
                    rate: self.cfg.network.learning_rate,
                })
                .map_err(inp)?,
            Phase::Test => self.net.set_learning(Learning::Frozen).map_err(inp)?,
        }
        // A new phase draws its own group currents at once.
        self.babble_left_ms = 0;
        Ok(())
    }

    fn phase_noise(&self) -> &config::PhaseNoise {
        match self.phase {
            Phase::Train => &self.cfg.exploration.train,
            Phase::Test => &self.cfg.exploration.test,
        }
    }

    /// Takes the parts of `cfg` a running brain may change (decoding,
    /// exploration, `learning.reward_scale`; the rest must be as before
    /// and is ignored): the next period runs with them. The network, the
    /// phase and the random streams are left as they are.
    pub fn retune(&mut self, cfg: &BrainConfig) -> Result<(), BrainError> {
        cfg.validate()?;
        self.cfg.decoding = cfg.decoding.clone();
        self.cfg.exploration = cfg.exploration.clone();
        self.cfg.learning.reward_scale = cfg.learning.reward_scale;
        let std = self.phase_noise().neuron_std;
        self.net
            .set_noise(self.groups.motor_pop, Noise { mean: 0.0, std })
            .map_err(BrainError::Input)
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// One control period: reward, encode, explore, run, decode.
    pub fn tick(&mut self, input: &SensorInput, reward: f32) -> Result<Action, BrainError> {
        if input.range.iter().any(|r| r.is_nan()) {
            return Err(BrainError::BadInput("NaN ultrasonic range".into()));
        }
        let inp = BrainError::Input;
        if self.phase == Phase::Train {
            let l = &self.cfg.learning;
            let r = f64::from(reward) * l.reward_scale;
            let rpe = if l.baseline_tau > 0.0 {
                let dt = f64::from(self.cfg.encoding.period_ms) * 1e-3;
                let rpe = r - self.baseline;
                self.baseline += rpe * (dt / l.baseline_tau).min(1.0);
                rpe
            } else {
                r
            };
            if rpe != 0.0 {
                self.net.reward(rpe).map_err(inp)?;
            }
        }
        let e = &self.cfg.encoding;
        for side in 0..2 {
            let t = encode_target(&input.colour[side], e);
            let o = encode_obstacle(input.range[side], e);
            self.net
                .set_group_current(self.groups.tar[side], t)
                .map_err(inp)?;
            self.net
                .set_group_current(self.groups.obs[side], o)
                .map_err(inp)?;
        }
        let mut left = e.period_ms;
        let bias = self.cfg.exploration.motor_bias;
        while left > 0 {
            // Group draws change only at their own boundaries, which may
            // fall inside a period: run up to each boundary.
            if self.babble_left_ms == 0 {
                let n = self.phase_noise();
                let (std, hold) = (n.group_std, n.hold_ms);
                let normal = Normal::new(0.0, std).expect("validated std");
                self.babble = [normal.sample(&mut self.rng), normal.sample(&mut self.rng)];
                self.babble_left_ms = hold;
            }
            let chunk = left.min(self.babble_left_ms);
            for side in 0..2 {
                self.net
                    .set_group_current(self.groups.motor[side], bias + self.babble[side])
                    .map_err(inp)?;
            }
            self.net.run(chunk);
            left -= chunk;
            self.babble_left_ms -= chunk;
        }
        self.net.take_group_spike_counts_into(&mut self.counts);
        let counts = &self.counts;
        let c = self
            .groups
            .motor
            .map(|g| counts.get(g.index()).copied().unwrap_or(0));
        self.last_counts = c;
        let d = c[1] as f64 / self.groups.motor_size[1] - c[0] as f64 / self.groups.motor_size[0];
        let s = self.cfg.decoding.smoothing;
        self.smoothed += s * (d - self.smoothed);
        self.ticks += 1;
        Ok(decode(self.smoothed, input.range, &self.cfg.decoding))
    }

    /// Mean weight of every connection group, as `(pre, post, mean)`
    /// (the 8 curves of the paper's Figure 9 for the paper's network).
    pub fn group_weights(&self) -> Vec<(String, String, f64)> {
        let name = |g| {
            self.net
                .group_info(g)
                .map_or_else(String::new, |i| i.name.clone())
        };
        self.net
            .group_mean_weights()
            .into_iter()
            .map(|w| (name(w.pre), name(w.post), w.mean))
            .collect()
    }

    /// Motor spike counts `[ML, MR]` of the last period.
    pub fn last_motor_counts(&self) -> [u64; 2] {
        self.last_counts
    }

    /// Periods run so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The network.
    pub fn network(&self) -> &Network {
        &self.net
    }

    /// The network, mutably (observation that needs a sync).
    pub fn network_mut(&mut self) -> &mut Network {
        &mut self.net
    }

    /// The config.
    pub fn config(&self) -> &BrainConfig {
        &self.cfg
    }
}
