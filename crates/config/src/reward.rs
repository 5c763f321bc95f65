//! The reward node's parameters (`config/reward.yaml`): the node's own
//! settings and the sensor-derived rule ([`SensorRewardConfig`]) embedded
//! as the `rule` table.

use serde::Deserialize;
use snn_nav_reward::SensorRewardConfig;

use crate::decl::Declaration;
use crate::error::{ConfigError, positive};
use crate::file::Params;
use crate::load::NodeParams;
use crate::qos::SensorQos;
use crate::shipped;

/// How the reward node paces itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RewardTimeMode {
    /// Judge each frame once its four readings (same stamp) are in.
    Lockstep,
    /// Judge the latest readings every control period.
    Realtime,
}

/// Every parameter of the reward node.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardParams {
    /// The robot profile (`config/robots/NAME.yaml`) laid under the
    /// user's parameters (see [`crate::robot`]).
    pub robot: String,
    /// Lockstep or realtime.
    pub time_mode: RewardTimeMode,
    /// Take time from `/clock` (simulated time) instead of the wall clock,
    /// as every ROS 2 node does with `use_sim_time`.
    pub use_sim_time: bool,
    /// Realtime judging period (s).
    pub control_period: f64,
    /// Realtime: judge nothing while a sensor is silent this long (s).
    pub sensor_timeout: f64,
    /// Frame id of the published reward.
    pub frame_id: String,
    /// QoS of the sensor subscriptions.
    pub sensor_qos: SensorQos,
    /// The rule.
    pub rule: SensorRewardConfig,
}

impl NodeParams for RewardParams {
    const NODE: &'static str = "reward";
    const SHIPPED: &'static str = shipped::REWARD;
    const SHIPPED_PATH: &'static str = "config/reward.yaml";

    fn from_params(p: &Params) -> Result<Self, ConfigError> {
        Ok(p.deserialize()?)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        crate::robot::check(&self.robot)?;
        positive("control_period", self.control_period)?;
        positive("sensor_timeout", self.sensor_timeout)?;
        self.sensor_qos.validate()?;
        self.rule
            .validate()
            .map_err(|e| ConfigError::invalid(format!("rule.{}", e.field), e.message))
    }

    fn declarations() -> &'static [Declaration] {
        crate::decl::reward::DECLARATIONS
    }
}
