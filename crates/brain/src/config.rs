//! The brain's parameters (`config/brain.yaml`, under `brain:`).

use serde::{Deserialize, Serialize};
use snn_nav_spiking::NetworkConfig;

/// Why the brain's config is unusable.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{field}: {message}")]
pub struct BrainConfigError {
    /// The dotted parameter path.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

fn err(field: &str, message: impl Into<String>) -> BrainConfigError {
    BrainConfigError {
        field: field.to_owned(),
        message: message.into(),
    }
}

fn finite_at_least(field: &str, v: f64, min: f64) -> Result<(), BrainConfigError> {
    if v.is_finite() && v >= min {
        Ok(())
    } else {
        Err(err(field, format!("must be finite and >= {min}, got {v}")))
    }
}

/// The network's group names that the brain drives and reads.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupNames {
    /// Target seen on the left.
    pub target_left: String,
    /// Target seen on the right.
    pub target_right: String,
    /// Obstacle on the left.
    pub obstacle_left: String,
    /// Obstacle on the right.
    pub obstacle_right: String,
    /// Left motor.
    pub motor_left: String,
    /// Right motor.
    pub motor_right: String,
}

/// How the colour readings drive the target groups.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetEncoding {
    /// The target's colour `[r, g, b]` in [0, 1], as the sensors report it.
    pub colour: [f32; 3],
    /// Largest per-channel difference still read as the target.
    pub colour_tolerance: f32,
    /// Current (pA-like Izhikevich units) into each neuron of the group when
    /// the target is seen at all (intensity just above 0).
    pub current_seen: f64,
    /// Extra current per unit of intensity (intensity 1 adds all of it).
    pub current_per_intensity: f64,
}

/// How the ultrasonic ranges drive the obstacle groups.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleEncoding {
    /// At or below this range (m) the drive is full.
    pub near: f64,
    /// At or beyond this range (m) there is no drive.
    pub far: f64,
    /// Current into each neuron of the group at full drive (linear in
    /// between).
    pub current_max: f64,
}

/// Sensor encoding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncodingConfig {
    /// Control period in network steps (ms): the sensors are encoded and a
    /// command decoded once per period (paper: 10 ms).
    pub period_ms: u32,
    /// Target groups.
    pub target: TargetEncoding,
    /// Obstacle groups.
    pub obstacle: ObstacleEncoding,
    /// Gaussian noise std (per ms) on every sensory neuron, so that neurons
    /// with the same drive do not fire in lock step.
    pub sensory_noise_std: f64,
    /// Periods a lost sensor message is replaced by the last reading of its
    /// channel ([`crate::SensorHold`]); 0 never holds.
    pub hold_periods: u32,
}

/// Motor decoding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecodingConfig {
    /// Forward speed (m/s), constant: the network steers.
    pub base_speed: f64,
    /// Turn rate (rad/s) per unit of smoothed (MR − ML) spikes per neuron
    /// per period.
    pub turn_gain: f64,
    /// Largest turn rate commanded (rad/s).
    pub max_angular: f64,
    /// Smoothing of the spike-count difference, per period, in (0, 1]:
    /// 1 uses the last period alone.
    pub smoothing: f64,
    /// Speed governor: below this nearest ultrasonic range (m) the forward
    /// speed is scaled down linearly...
    pub slow_range: f64,
    /// ...reaching 0 at this range (m). Turning is not limited, so the robot
    /// can always turn away on the spot (a circular robot turning in place
    /// cannot hit anything).
    pub stop_range: f64,
    /// The robot's own limits: no command exceeds them.
    pub limits: CommandLimits,
}

/// What the robot (its driver, its motors) can do. A command beyond any of
/// these is scaled down as a whole, linear and angular by the same factor,
/// so that its turning radius is kept: the law the simulator applies to a
/// command beyond its wheels (`snn_nav_world::World::set_twist`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandLimits {
    /// Largest forward or backward speed (m/s) the driver accepts.
    pub max_linear: f64,
    /// Largest turn rate (rad/s) the driver accepts.
    pub max_angular: f64,
    /// Wheel radius (m), to turn a twist into wheel speeds.
    pub wheel_radius: f64,
    /// Distance between the wheels (m).
    pub axle_length: f64,
    /// Largest wheel angular speed (rad/s), either direction.
    pub max_wheel_speed: f64,
}

impl CommandLimits {
    /// The factor in (0, 1] that brings the twist (`linear` m/s, `angular`
    /// rad/s) within every limit; exactly 1 when it is within them already.
    pub fn scale(&self, linear: f64, angular: f64) -> f64 {
        // The wheel speeds as the simulator computes them from a twist.
        let half = 0.5 * angular * self.axle_length;
        let wheel = ((linear - half) / self.wheel_radius)
            .abs()
            .max(((linear + half) / self.wheel_radius).abs());
        let mut k: f64 = 1.0;
        for (value, max) in [
            (linear.abs(), self.max_linear),
            (angular.abs(), self.max_angular),
            (wheel, self.max_wheel_speed),
        ] {
            if value > max {
                k = k.min(max / value);
            }
        }
        k
    }
}

/// Random currents into the motor groups for one phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseNoise {
    /// Each motor group gets an extra current drawn from N(0, group_std),
    /// redrawn every `hold_ms`, independently for the two groups (the same
    /// law on both sides: no left/right bias).
    pub group_std: f64,
    /// How long a group draw is held (ms).
    pub hold_ms: u32,
    /// Per-neuron Gaussian noise std, drawn every ms.
    pub neuron_std: f64,
}

/// Exploration currents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplorationConfig {
    /// Constant current into every motor neuron, both phases.
    pub motor_bias: f64,
    /// Training: "motor babbling", so that the robot tries turns.
    pub train: PhaseNoise,
    /// Testing: background currents that keep the robot moving and turning
    /// when nothing is sensed.
    pub test: PhaseNoise,
}

/// Learning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearningConfig {
    /// Multiplies every reward before it enters dopamine.
    pub reward_scale: f64,
    /// Time constant (s) of the running mean of the reward that is
    /// subtracted before it enters dopamine, so that dopamine signals
    /// reward prediction error rather than reward (0: no baseline, the
    /// paper's rule).
    pub baseline_tau: f64,
}

/// Every brain parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrainConfig {
    /// The spiking network.
    pub network: NetworkConfig,
    /// Group names.
    pub groups: GroupNames,
    /// Sensors to currents.
    pub encoding: EncodingConfig,
    /// Spikes to wheels.
    pub decoding: DecodingConfig,
    /// Exploration.
    pub exploration: ExplorationConfig,
    /// Learning.
    pub learning: LearningConfig,
}

impl BrainConfig {
    /// The brain node's top-level parameters that make up a `BrainConfig`
    /// (config/brain.yaml; the node's other parameters are its own), e.g.
    /// for `snn_nav_config::Params::deserialize_keys`.
    pub const PARAMETER_KEYS: [&'static str; 6] = [
        "network",
        "groups",
        "encoding",
        "decoding",
        "exploration",
        "learning",
    ];

    /// Checks every value (the network's own checks included).
    pub fn validate(&self) -> Result<(), BrainConfigError> {
        self.network
            .validate()
            .map_err(|e| err("network", e.to_string()))?;
        let e = &self.encoding;
        if e.period_ms == 0 {
            return Err(err("encoding.period_ms", "must be >= 1"));
        }
        for (i, c) in e.target.colour.iter().enumerate() {
            if !(c.is_finite() && (0.0..=1.0).contains(c)) {
                return Err(err(
                    "encoding.target.colour",
                    format!("channel {i} must be in [0, 1], got {c}"),
                ));
            }
        }
        finite_at_least(
            "encoding.target.colour_tolerance",
            f64::from(e.target.colour_tolerance),
            0.0,
        )?;
        finite_at_least("encoding.target.current_seen", e.target.current_seen, 0.0)?;
        finite_at_least(
            "encoding.target.current_per_intensity",
            e.target.current_per_intensity,
            0.0,
        )?;
        if e.hold_periods > 1000 {
            return Err(err(
                "encoding.hold_periods",
                format!(
                    "must be <= 1000 (10 s of 10 ms periods), got {}",
                    e.hold_periods
                ),
            ));
        }
        finite_at_least("encoding.obstacle.near", e.obstacle.near, 0.0)?;
        finite_at_least("encoding.obstacle.current_max", e.obstacle.current_max, 0.0)?;
        if !(e.obstacle.far.is_finite() && e.obstacle.far > e.obstacle.near) {
            return Err(err(
                "encoding.obstacle.far",
                format!(
                    "must be finite and > encoding.obstacle.near ({}), got {}",
                    e.obstacle.near, e.obstacle.far
                ),
            ));
        }
        finite_at_least("encoding.sensory_noise_std", e.sensory_noise_std, 0.0)?;
        let d = &self.decoding;
        finite_at_least("decoding.base_speed", d.base_speed, 0.0)?;
        finite_at_least("decoding.turn_gain", d.turn_gain, 0.0)?;
        finite_at_least("decoding.max_angular", d.max_angular, 0.0)?;
        finite_at_least("decoding.stop_range", d.stop_range, 0.0)?;
        if !(d.slow_range.is_finite() && d.slow_range > d.stop_range) {
            return Err(err(
                "decoding.slow_range",
                format!(
                    "must be finite and > decoding.stop_range ({}), got {}",
                    d.stop_range, d.slow_range
                ),
            ));
        }
        let l = &d.limits;
        for (field, v) in [
            ("decoding.limits.max_linear", l.max_linear),
            ("decoding.limits.max_angular", l.max_angular),
            ("decoding.limits.wheel_radius", l.wheel_radius),
            ("decoding.limits.axle_length", l.axle_length),
            ("decoding.limits.max_wheel_speed", l.max_wheel_speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(field, format!("must be finite and > 0, got {v}")));
            }
        }
        if !(d.smoothing.is_finite() && d.smoothing > 0.0 && d.smoothing <= 1.0) {
            return Err(err(
                "decoding.smoothing",
                format!("must be in (0, 1], got {}", d.smoothing),
            ));
        }
        let x = &self.exploration;
        if !x.motor_bias.is_finite() {
            return Err(err("exploration.motor_bias", "must be finite"));
        }
        for (phase, n) in [("train", &x.train), ("test", &x.test)] {
            finite_at_least(&format!("exploration.{phase}.group_std"), n.group_std, 0.0)?;
            finite_at_least(
                &format!("exploration.{phase}.neuron_std"),
                n.neuron_std,
                0.0,
            )?;
            if n.hold_ms == 0 {
                return Err(err(&format!("exploration.{phase}.hold_ms"), "must be >= 1"));
            }
        }
        finite_at_least("learning.reward_scale", self.learning.reward_scale, 0.0)?;
        finite_at_least("learning.baseline_tau", self.learning.baseline_tau, 0.0)?;
        Ok(())
    }
}
