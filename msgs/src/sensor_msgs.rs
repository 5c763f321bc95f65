//! `sensor_msgs`: range sensors and laser scans.
//!
//! `sensor_msgs/msg/Range` has two layouts on the wire under one DDS type
//! name: Jazzy's ends with `float32 variance`, Humble's (and every
//! distribution before Jazzy) does not. DDS matches on the name alone, so
//! both arrive at the same reader. [`Range`] reads both, telling them apart
//! by the sample's length: a sample that ends after `range` is Humble's,
//! and its `variance` reads as 0 ("unknown", as Jazzy documents 0). It
//! writes Jazzy's; [`RangeHumble`] writes Humble's, for a peer built on
//! Humble.

use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use crate::{ros_message, std_msgs::Header};

/// `sensor_msgs/msg/Range` in its **Jazzy** layout (with the trailing
/// `variance`); reads Humble's layout too (see the module docs).
///
/// REP-117: `range` is `+inf` when nothing is within `max_range` and `-inf`
/// when something is closer than `min_range` can measure.
#[derive(Serialize, Clone, Debug, PartialEq, Default)]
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

const RANGE_FIELDS: &[&str] = &[
    "header",
    "radiation_type",
    "field_of_view",
    "min_range",
    "max_range",
    "range",
    "variance",
];

struct RangeVisitor;

impl<'de> Visitor<'de> for RangeVisitor {
    type Value = Range;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("sensor_msgs/msg/Range (Jazzy or Humble layout)")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Range, A::Error> {
        fn field<'de, T: Deserialize<'de>, A: SeqAccess<'de>>(
            seq: &mut A,
            i: usize,
        ) -> Result<T, A::Error> {
            seq.next_element()?
                .ok_or_else(|| de::Error::invalid_length(i, &"the fields of sensor_msgs/msg/Range"))
        }
        let header = field(&mut seq, 0)?;
        let radiation_type = field(&mut seq, 1)?;
        let field_of_view = field(&mut seq, 2)?;
        let min_range = field(&mut seq, 3)?;
        let max_range = field(&mut seq, 4)?;
        let range = field(&mut seq, 5)?;
        // Humble's sample ends here: reading past its end fails, and
        // `variance` is then unknown (0).
        let variance = seq.next_element::<f32>().ok().flatten().unwrap_or(0.0);
        Ok(Range {
            header,
            radiation_type,
            field_of_view,
            min_range,
            max_range,
            range,
            variance,
        })
    }
}

impl<'de> Deserialize<'de> for Range {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("Range", RANGE_FIELDS, RangeVisitor)
    }
}

/// `sensor_msgs/msg/Range` in the layout of Humble and earlier
/// distributions (no `variance`), for publishing to a peer built on them.
/// Same DDS type name as [`Range`].
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct RangeHumble {
    /// Stamp of the reading; frame of the sensor.
    pub header: Header,
    /// [`Range::ULTRASOUND`] or [`Range::INFRARED`].
    pub radiation_type: u8,
    /// Full opening angle of the beam [rad].
    pub field_of_view: f32,
    /// Smallest measurable range [m].
    pub min_range: f32,
    /// Largest measurable range [m].
    pub max_range: f32,
    /// The range [m] (or ±inf).
    pub range: f32,
}

impl ros2_client::Message for RangeHumble {}

impl crate::RosMessage for RangeHumble {
    const PACKAGE: &'static str = "sensor_msgs";
    const NAME: &'static str = "Range";
}

impl From<&Range> for RangeHumble {
    fn from(r: &Range) -> Self {
        Self {
            header: r.header.clone(),
            radiation_type: r.radiation_type,
            field_of_view: r.field_of_view,
            min_range: r.min_range,
            max_range: r.max_range,
            range: r.range,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{from_cdr, to_cdr};

    fn sample() -> Range {
        Range {
            header: Header::new(Default::default(), "ultrasonic_left"),
            radiation_type: Range::ULTRASOUND,
            field_of_view: 0.5,
            min_range: 0.02,
            max_range: 4.0,
            range: 1.25,
            variance: 0.0001,
        }
    }

    #[test]
    fn reads_both_layouts_by_length() {
        let jazzy = sample();
        let jb = to_cdr(&jazzy).unwrap();
        assert_eq!(from_cdr::<Range>(&jb).unwrap(), jazzy);
        let humble = RangeHumble::from(&jazzy);
        let hb = to_cdr(&humble).unwrap();
        assert_eq!(hb.len() + 4, jb.len(), "Humble's layout is 4 bytes shorter");
        assert_eq!(hb[..], jb[..hb.len()], "and otherwise the same bytes");
        let read = from_cdr::<Range>(&hb).unwrap();
        assert_eq!(read.variance, 0.0, "unknown");
        assert_eq!(read.range, 1.25);
        assert_eq!(from_cdr::<RangeHumble>(&hb).unwrap(), humble);
    }

    #[test]
    fn a_truncated_sample_is_still_refused() {
        let jb = to_cdr(&sample()).unwrap();
        // Missing `range` as well: neither layout.
        assert!(from_cdr::<Range>(&jb[..jb.len() - 8]).is_err());
    }
}

/// `sensor_msgs/msg/LaserScan`: one scan of a planar laser range-finder
/// (angles CCW around z, zero along x; REP-117 for the special values).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct LaserScan {
    /// Acquisition time of the first ray; frame of the scanner.
    pub header: Header,
    /// Start angle of the scan [rad].
    pub angle_min: f32,
    /// End angle of the scan [rad].
    pub angle_max: f32,
    /// Angular distance between measurements [rad].
    pub angle_increment: f32,
    /// Time between measurements [s].
    pub time_increment: f32,
    /// Time between scans [s].
    pub scan_time: f32,
    /// Minimum valid range [m].
    pub range_min: f32,
    /// Maximum valid range [m].
    pub range_max: f32,
    /// Range data [m], one per ray from `angle_min`.
    pub ranges: Vec<f32>,
    /// Intensity data (device-specific units); may be empty.
    pub intensities: Vec<f32>,
}
ros_message!(LaserScan, "sensor_msgs", "LaserScan");

/// `sensor_msgs/msg/Image`: an uncompressed image, row-major from the
/// top-left pixel (the brain's live spike raster, `mono8`).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Image {
    /// Acquisition time; frame of the camera (empty: not spatial).
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Pixel layout (`mono8`, `rgb8`, ...).
    pub encoding: String,
    /// Byte order of multi-byte pixels (0: little endian).
    pub is_bigendian: u8,
    /// Row length in bytes.
    pub step: u32,
    /// `height * step` bytes.
    pub data: Vec<u8>,
}
ros_message!(Image, "sensor_msgs", "Image");

/// `sensor_msgs/msg/CompressedImage`: an encoded image (used inside
/// `visualization_msgs/Marker` as its texture).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct CompressedImage {
    /// Stamp and camera frame.
    pub header: Header,
    /// Codec: `jpeg` or `png`.
    pub format: String,
    /// Encoded bytes.
    pub data: Vec<u8>,
}
ros_message!(CompressedImage, "sensor_msgs", "CompressedImage");
