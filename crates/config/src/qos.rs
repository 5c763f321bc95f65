//! QoS a user chooses for the sensor topics, to meet a robot driver's
//! publishers (SPEC section 8: some publish reliable, some best effort, with
//! depths from 1 to 10).

use serde::Deserialize;

use crate::error::ConfigError;

/// Reliability of a reader or writer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reliability {
    /// Best effort: a reader matches best-effort and reliable writers alike
    /// (rclcpp's `SensorDataQoS`).
    BestEffort,
    /// Reliable: a reader matches only reliable writers.
    Reliable,
}

/// QoS of the sensor topics (`sensor_qos` in the parameter files).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorQos {
    /// Reliability.
    pub reliability: Reliability,
    /// History depth (keep last).
    pub depth: u32,
}

impl SensorQos {
    /// Checks the depth (1..=10000).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if (1..=10_000).contains(&self.depth) {
            Ok(())
        } else {
            Err(ConfigError::invalid(
                "sensor_qos.depth",
                format!("must be in [1, 10000], got {}", self.depth),
            ))
        }
    }
}
