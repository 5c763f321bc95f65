//! The brain node's parameters (`config/brain.yaml`): the node's own
//! settings, and the pure brain's [`BrainConfig`] embedded as the file's
//! `network`, `groups`, `encoding`, `decoding`, `exploration` and
//! `learning` tables.

use serde::Deserialize;
use snn_nav_brain::{BrainConfig, Phase};

use crate::decl::Declaration;
use crate::error::{ConfigError, non_negative, positive};
use crate::file::Params;
use crate::load::NodeParams;
use crate::qos::SensorQos;
use crate::shipped;
use crate::simulator::CmdVelType;

/// How the brain paces itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BrainTimeMode {
    /// One period per complete sensor frame (all four sensors, and the
    /// reward when `require_reward`, with the same stamp): as fast as the
    /// simulator and the network compute, and deterministic.
    Lockstep,
    /// One period every `control_period` of wall time, on the latest
    /// readings (a real robot).
    Realtime,
}

/// Periodic checkpoints of the brain node.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointParams {
    /// Directory of numbered checkpoints ("": none).
    pub dir: String,
    /// Simulated (lockstep) or wall (realtime) seconds between checkpoints.
    pub interval: f64,
    /// Checkpoints kept (at least 2).
    pub keep: usize,
}

/// The brain node's own settings (everything in `config/brain.yaml` that is
/// not the pure brain's [`BrainConfig`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrainNodeParams {
    /// The robot profile (`config/robots/NAME.yaml`) laid under the
    /// user's parameters (see [`crate::robot`]).
    pub robot: String,
    /// Lockstep or realtime.
    pub time_mode: BrainTimeMode,
    /// Take time from `/clock` (simulated time) instead of the wall clock,
    /// as every ROS 2 node does with `use_sim_time`.
    pub use_sim_time: bool,
    /// Starting phase.
    pub phase: Phase,
    /// Seed of the network and of exploration.
    pub seed: u64,
    /// Realtime: the control period (s); must match `encoding.period_ms`.
    pub control_period: f64,
    /// A sensor silent for this long (s, wall) stops the robot and pauses
    /// learning until it returns.
    pub sensor_timeout: f64,
    /// Lockstep: wait for the reward topic's message of each frame too.
    pub require_reward: bool,
    /// Lockstep: a frame still missing sensor messages this long (s, wall)
    /// after its first part arrived is completed from the last readings
    /// (`encoding.hold_periods`), so a lost message costs this much wall
    /// time instead of `sensor_timeout`.
    pub lockstep_grace: f64,
    /// Load the network from this file at start if it exists, and save to
    /// it on shutdown ("": neither).
    pub state_file: String,
    /// Record what the node publishes into this MCAP file ("": none).
    pub record: String,
    /// Window of each `~/spike_raster` image, s (simulated; 0: none).
    pub spike_raster_period: f64,
    /// Periodic checkpoints.
    pub checkpoint: CheckpointParams,
    /// Seconds (simulated) between `~/group_weights` messages.
    pub group_weights_period: f64,
    /// Record a spike raster of this many seconds at each phase start, for
    /// the figures (0: none; read through the node's handle).
    pub record_raster_seconds: f64,
    /// Message type published on `cmd_vel`.
    pub cmd_vel_type: CmdVelType,
    /// Frame id of a `TwistStamped` command (the robot's body frame).
    pub base_frame: String,
    /// QoS of the sensor subscriptions.
    pub sensor_qos: SensorQos,
}

/// Every parameter of the brain node.
#[derive(Debug, Clone, PartialEq)]
pub struct BrainParams {
    /// The node's own settings.
    pub node: BrainNodeParams,
    /// The pure brain: network, encoding, decoding, exploration, learning.
    pub brain: BrainConfig,
}

impl NodeParams for BrainParams {
    const NODE: &'static str = "brain";
    const SHIPPED: &'static str = shipped::BRAIN;
    const SHIPPED_PATH: &'static str = "config/brain.yaml";

    fn from_params(p: &Params) -> Result<Self, ConfigError> {
        Ok(Self {
            node: p.deserialize_except(&BrainConfig::PARAMETER_KEYS)?,
            brain: p.deserialize_keys(&BrainConfig::PARAMETER_KEYS)?,
        })
    }

    fn validate(&self) -> Result<(), ConfigError> {
        let n = &self.node;
        crate::robot::check(&n.robot)?;
        for (name, v) in [
            ("control_period", n.control_period),
            ("sensor_timeout", n.sensor_timeout),
            ("lockstep_grace", n.lockstep_grace),
            ("checkpoint.interval", n.checkpoint.interval),
            ("group_weights_period", n.group_weights_period),
        ] {
            positive(name, v)?;
        }
        non_negative("record_raster_seconds", n.record_raster_seconds)?;
        non_negative("spike_raster_period", n.spike_raster_period)?;
        n.sensor_qos.validate()?;
        let period_ms = (n.control_period * 1000.0).round();
        if period_ms as u32 != self.brain.encoding.period_ms {
            return Err(ConfigError::invalid(
                "control_period",
                format!(
                    "{} s does not match encoding.period_ms = {}",
                    n.control_period, self.brain.encoding.period_ms
                ),
            ));
        }
        self.brain
            .validate()
            .map_err(|e| ConfigError::invalid(e.field, e.message))
    }

    fn declarations() -> &'static [Declaration] {
        crate::decl::brain::DECLARATIONS
    }
}
