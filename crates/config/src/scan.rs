//! The scan_to_range node's parameters (`config/scan_to_range.yaml`): two
//! sectors of a planar laser scan, each published as one ultrasonic
//! `Range`.

use serde::Deserialize;

use crate::decl::Declaration;
use crate::error::{ConfigError, non_negative};
use crate::file::Params;
use crate::load::NodeParams;
use crate::qos::SensorQos;
use crate::shipped;

/// One sector of the scan, standing for one ranger.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sector {
    /// Centre angle (rad, CCW from the scanner's x axis).
    pub angle: f64,
    /// Opening angle (rad), published as the Range's `field_of_view`.
    pub width: f64,
    /// Frame id of the published Range.
    pub frame_id: String,
}

/// The kind of ranger the published Range says it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RadiationType {
    /// `Range::ULTRASOUND`.
    Ultrasound,
    /// `Range::INFRARED`.
    Infrared,
}

/// Every parameter of the scan_to_range node.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScanParams {
    /// The robot profile (`config/robots/NAME.yaml`) laid under the
    /// user's parameters (see [`crate::robot`]); a profile may set the
    /// sectors for its scanner.
    pub robot: String,
    /// Accepted as every ROS 2 node does; the Range stamps are the scan's.
    pub use_sim_time: bool,
    /// The sector published on `ultrasonic/left`.
    pub left: Sector,
    /// The sector published on `ultrasonic/right`.
    pub right: Sector,
    /// Largest range published (m); 0: the scan's `range_max`.
    pub max_range: f64,
    /// What the published Range says it is.
    pub radiation_type: RadiationType,
    /// QoS of the `scan` subscription.
    pub scan_qos: SensorQos,
}

impl NodeParams for ScanParams {
    const NODE: &'static str = "scan_to_range";
    const SHIPPED: &'static str = shipped::SCAN_TO_RANGE;
    const SHIPPED_PATH: &'static str = "config/scan_to_range.yaml";

    fn from_params(p: &Params) -> Result<Self, ConfigError> {
        Ok(p.deserialize()?)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        crate::robot::check(&self.robot)?;
        for (side, s) in [("left", &self.left), ("right", &self.right)] {
            if !(s.angle.is_finite() && s.angle.abs() <= std::f64::consts::PI) {
                return Err(ConfigError::invalid(
                    format!("{side}.angle"),
                    format!("must be in [-pi, pi], got {}", s.angle),
                ));
            }
            if !(s.width.is_finite() && s.width > 0.0 && s.width <= std::f64::consts::TAU) {
                return Err(ConfigError::invalid(
                    format!("{side}.width"),
                    format!("must be in (0, 2 pi], got {}", s.width),
                ));
            }
        }
        non_negative("max_range", self.max_range)?;
        self.scan_qos.validate().map_err(|e| match e {
            ConfigError::Invalid { message, .. } => ConfigError::invalid("scan_qos.depth", message),
            e => e,
        })
    }

    fn declarations() -> &'static [Declaration] {
        crate::decl::scan::DECLARATIONS
    }
}
