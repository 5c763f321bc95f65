//! `sensor_msgs`: range sensors.

use serde::{Deserialize, Serialize};

use crate::{ros_message, std_msgs::Header};

/// `sensor_msgs/msg/Range` in its **Jazzy** layout (with the trailing
/// `variance`, which Humble lacks: the two are not wire-compatible).
///
/// REP-117: `range` is `+inf` when nothing is within `max_range` and `-inf`
/// when something is closer than `min_range` can measure.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Range {
    /// Stamp of the reading; frame of the sensor (x along its axis).
    pub header: Header,
    /// [`Range::ULTRASOUND`] or [`Range::INFRARED`].
    pub radiation_type: u8,
    /// Full opening angle of the beam [rad]; a reading may come from
    /// anywhere within ±`field_of_view`/2 of the x axis.
    pub field_of_view: f32,
    /// Smallest measurable range [m].
    pub min_range: f32,
    /// Largest measurable range [m].
    pub max_range: f32,
    /// The range [m] (or ±inf, see above).
    pub range: f32,
    /// Variance of `range` [m²]; 0 means unknown.
    pub variance: f32,
}
ros_message!(Range, "sensor_msgs", "Range", {
    ULTRASOUND: u8 = 0,
    INFRARED: u8 = 1,
});
