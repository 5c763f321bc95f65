//! Sensor readings on the wire: the simulator's readings as
//! `sensor_msgs/Range` (ultrasonic) and `snn_nav_msgs/ColourReading`, and
//! the checked readings the brain and the reward node take from them.
//!
//! A reading that cannot be true is refused with the reason, so that it
//! never reaches the network or the reward rule: a NaN or negative range
//! (REP-117 allows only ±inf beside finite ranges ≥ 0), a non-finite colour
//! component, an intensity outside [0, 1].

use snn_nav_brain::ColourSample;
use snn_nav_msgs::msg::ColourReading;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::ColorRGBA;
use snn_nav_world::RangeReading;

use crate::time::header;

/// The topics of the four sensors, in slot order: ultrasonic left, right,
/// colour left, right (relative names, remappable).
pub const SENSOR_TOPICS: [&str; 4] = [
    "ultrasonic/left",
    "ultrasonic/right",
    "colour/left",
    "colour/right",
];

/// Why a reading was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BadReading {
    /// A range that is NaN.
    #[error("range is NaN")]
    NanRange,
    /// A finite range below zero.
    #[error("negative range {0} m")]
    NegativeRange(f32),
    /// A colour component that is NaN or infinite.
    #[error("colour.{component} is {value}")]
    NonFiniteColour {
        /// `r`, `g`, `b` or `a`.
        component: &'static str,
        /// Its value.
        value: f32,
    },
    /// An intensity outside [0, 1] (or not finite).
    #[error("intensity {0} outside [0, 1]")]
    Intensity(f32),
}

/// `sensor_msgs/Range` of one simulated ultrasonic reading, stamped `ns`
/// in `frame`; `noise_std` (m) gives the variance.
pub fn range_message(ns: u64, frame: &str, r: &RangeReading, noise_std: f64) -> Range {
    Range {
        header: header(ns, frame),
        radiation_type: Range::ULTRASOUND,
        field_of_view: r.field_of_view,
        min_range: r.min_range,
        max_range: r.max_range,
        range: r.range,
        variance: (noise_std * noise_std) as f32,
    }
}

/// `snn_nav_msgs/ColourReading` of one simulated colour reading, stamped
/// `ns` in `frame`, from a sensor of `field_of_view` (rad) and `max_range`
/// (m).
pub fn colour_message(
    ns: u64,
    frame: &str,
    c: &snn_nav_world::ColourReading,
    field_of_view: f64,
    max_range: f64,
) -> ColourReading {
    ColourReading {
        header: header(ns, frame),
        colour: ColorRGBA {
            r: c.colour.r,
            g: c.colour.g,
            b: c.colour.b,
            a: c.colour.a,
        },
        intensity: c.intensity,
        field_of_view: field_of_view as f32,
        min_range: 0.0,
        max_range: max_range as f32,
    }
}

/// The range of a `Range` message, checked.
pub fn range_reading(r: &Range) -> Result<f32, BadReading> {
    let x = r.range;
    if x.is_nan() {
        Err(BadReading::NanRange)
    } else if x.is_finite() && x < 0.0 {
        Err(BadReading::NegativeRange(x))
    } else {
        Ok(x)
    }
}

/// The colour and intensity of a `ColourReading` message, checked.
pub fn colour_sample(c: &ColourReading) -> Result<ColourSample, BadReading> {
    let k = &c.colour;
    for (component, value) in [("r", k.r), ("g", k.g), ("b", k.b), ("a", k.a)] {
        if !value.is_finite() {
            return Err(BadReading::NonFiniteColour { component, value });
        }
    }
    if !(c.intensity.is_finite() && (0.0..=1.0).contains(&c.intensity)) {
        return Err(BadReading::Intensity(c.intensity));
    }
    Ok(ColourSample {
        r: k.r,
        g: k.g,
        b: k.b,
        a: k.a,
        intensity: c.intensity,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn impossible_readings_are_refused_with_the_reason() {
        let mut r = Range::default();
        for ok in [0.0, 1.5, f32::INFINITY, f32::NEG_INFINITY] {
            r.range = ok;
            assert_eq!(range_reading(&r), Ok(ok));
        }
        r.range = f32::NAN;
        assert_eq!(range_reading(&r).unwrap_err().to_string(), "range is NaN");
        r.range = -0.5;
        assert_eq!(
            range_reading(&r).unwrap_err().to_string(),
            "negative range -0.5 m"
        );
        let mut c = ColourReading {
            intensity: 1.5,
            ..Default::default()
        };
        assert_eq!(
            colour_sample(&c).unwrap_err().to_string(),
            "intensity 1.5 outside [0, 1]"
        );
        c.intensity = 0.5;
        c.colour.g = f32::INFINITY;
        assert_eq!(
            colour_sample(&c).unwrap_err().to_string(),
            "colour.g is inf"
        );
    }
}
