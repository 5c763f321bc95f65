//! The brain node's parameters (`config/brain.yaml`).

use serde::Deserialize;
use snn_nav_brain::config::{
    DecodingConfig, EncodingConfig, ExplorationConfig, GroupNames, LearningConfig,
};
use snn_nav_brain::{BrainConfig, Phase};
use snn_nav_params::{ParamError, ParamFile};
use snn_nav_spiking::NetworkConfig;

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

/// Checkpointing.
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

/// Every parameter of the brain node.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrainParams {
    /// Lockstep or realtime.
    pub time_mode: BrainTimeMode,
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
    /// Periodic checkpoints.
    pub checkpoint: CheckpointParams,
    /// Seconds (simulated) between `~/group_weights` messages.
    pub group_weights_period: f64,
    /// Record a spike raster of this many seconds at each phase start, for
    /// the figures (0: none; read through the node's handle).
    pub record_raster_seconds: f64,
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

/// Why the parameters are unusable.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// Reading or typing failed.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A value is out of range.
    #[error("parameter `{name}`: {message}")]
    Invalid {
        /// The parameter.
        name: String,
        /// What is wrong.
        message: String,
    },
}

impl BrainParams {
    /// The shipped defaults (`config/brain.yaml`), then each file, then each
    /// `name:=value` override.
    pub fn load(
        namespace: &str,
        node: &str,
        files: &[String],
        overrides: &[String],
    ) -> Result<Self, ParamsError> {
        let shipped = ParamFile::parse(snn_nav_params::shipped::BRAIN, "config/brain.yaml")?;
        let mut params = shipped.node_params("/", "brain")?;
        for f in files {
            let file = ParamFile::read(std::path::Path::new(f))?;
            params.merge(file.node_params(namespace, node)?);
        }
        for o in overrides {
            params.apply_override(o)?;
        }
        let p: Self = params.deserialize()?;
        p.validate()?;
        Ok(p)
    }

    /// Checks ranges the types cannot express.
    pub fn validate(&self) -> Result<(), ParamsError> {
        let bad = |name: &str, message: String| ParamsError::Invalid {
            name: name.to_owned(),
            message,
        };
        for (name, v) in [
            ("control_period", self.control_period),
            ("sensor_timeout", self.sensor_timeout),
            ("lockstep_grace", self.lockstep_grace),
            ("checkpoint.interval", self.checkpoint.interval),
            ("group_weights_period", self.group_weights_period),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("must be finite and > 0, got {v}")));
            }
        }
        if !(self.record_raster_seconds.is_finite() && self.record_raster_seconds >= 0.0) {
            return Err(bad(
                "record_raster_seconds",
                format!(
                    "must be finite and >= 0, got {}",
                    self.record_raster_seconds
                ),
            ));
        }
        let period_ms = (self.control_period * 1000.0).round();
        if period_ms as u32 != self.encoding.period_ms {
            return Err(bad(
                "control_period",
                format!(
                    "{} s does not match encoding.period_ms = {}",
                    self.control_period, self.encoding.period_ms
                ),
            ));
        }
        self.brain_config()
            .validate()
            .map_err(|e| bad(&e.field, e.message))?;
        Ok(())
    }

    /// The pure brain's part of the parameters.
    pub fn brain_config(&self) -> BrainConfig {
        BrainConfig {
            network: self.network.clone(),
            groups: self.groups.clone(),
            encoding: self.encoding.clone(),
            decoding: self.decoding.clone(),
            exploration: self.exploration.clone(),
            learning: self.learning.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The node's parameters and `BrainConfig::PARAMETER_KEYS` name the same
    /// part of config/brain.yaml, so the tests and tools that build a
    /// `BrainConfig` from the file alone get what the node runs.
    #[test]
    fn brain_config_is_the_parameter_keys_part_of_the_file() {
        let node = BrainParams::load("/", "brain", &[], &[]).unwrap();
        let alone: BrainConfig =
            ParamFile::parse(snn_nav_params::shipped::BRAIN, "config/brain.yaml")
                .unwrap()
                .node_params("/", "brain")
                .unwrap()
                .deserialize_keys(&BrainConfig::PARAMETER_KEYS)
                .unwrap();
        assert_eq!(node.brain_config(), alone);
    }
}
