//! ROS 2 (Jazzy) message types used by snn-nav, wire-identical to their
//! `.msg` definitions.
//!
//! One module per ROS package, one struct per message, named as in ROS:
//! `snn_nav_msgs::sensor_msgs::Range` is `sensor_msgs/msg/Range`. Fields have
//! the ROS names, order and types, so that serde's derived (de)serialisation
//! through rustdds' CDR (XCDR1, as ros2-client uses) gives exactly the bytes
//! that rmw/rosidl give for that message.
//!
//! | module | ROS package | messages |
//! |---|---|---|
//! | [`builtin_interfaces`] | `builtin_interfaces` | `Time`, `Duration` |
//! | [`std_msgs`] | `std_msgs` | `Header`, `Float32`, `Float64`, `String`, `ColorRGBA`, `MultiArrayDimension`, `MultiArrayLayout`, `Float64MultiArray` |
//! | [`geometry_msgs`] | `geometry_msgs` | `Vector3`, `Point`, `Quaternion`, `Pose`, `PoseWithCovariance`, `Twist`, `TwistStamped`, `TwistWithCovariance`, `Transform`, `TransformStamped` |
//! | [`nav_msgs`] | `nav_msgs` | `Odometry` |
//! | [`sensor_msgs`] | `sensor_msgs` | `Range` (Jazzy layout, with `variance`), `CompressedImage` |
//! | [`tf2_msgs`] | `tf2_msgs` | `TFMessage` (`/tf`) |
//! | [`visualization_msgs`] | `visualization_msgs` | `Marker`, `MarkerArray`, `UVCoordinate`, `MeshFile` |
//! | [`rosgraph_msgs`] | `rosgraph_msgs` | `Clock` |
//! | [`rcl_interfaces`] | `rcl_interfaces` | `Log` (`/rosout`) |
//! | [`msg`] | `snn_nav_msgs` (this package) | `ColourReading`, `EpisodeEvent`, `Reward`, `GroupWeights`, `SpikeCounts` |
//!
//! # Sources of truth
//!
//! The `.msg` files are the definitions; the Rust types follow them:
//! `msgs/msg/*.msg` for this package's own messages (the ROS 2 interface
//! package `snn_nav_msgs`, buildable with colcon) and `msgs/ros2/<pkg>/msg/`
//! for our copies of the standard Jazzy definitions. The drift test
//! (`crates/msgs-reflect/tests/msg_definitions.rs`, in the dev-only crate
//! `snn-nav-msgs-reflect`, which no node links) parses every one of them,
//! reflects every Rust type through serde and fails on any difference in
//! field names, order, types, constants or default values.
//!
//! # Example
//!
//! ```
//! use snn_nav_msgs::{RosMessage, from_cdr, sensor_msgs::Range, std_msgs::Header, to_cdr};
//!
//! let reading = Range {
//!     header: Header::new(Default::default(), "ultrasonic_left_link"),
//!     radiation_type: Range::ULTRASOUND,
//!     range: f32::INFINITY, // REP-117: nothing in range
//!     ..Default::default()
//! };
//! assert_eq!(Range::dds_type_name(), "sensor_msgs::msg::dds_::Range_");
//! let bytes = to_cdr(&reading).unwrap(); // what goes on the wire
//! assert_eq!(from_cdr::<Range>(&bytes).unwrap(), reading);
//! // With ros2-client: node.create_topic(&name, Range::type_name(), &qos)
//! ```
//!
//! # ROS 2 distribution
//!
//! Jazzy and newer. `sensor_msgs/Range` gained a trailing `float32 variance`
//! in Jazzy, so Humble's `Range` is not wire-compatible with ours (and DDS
//! will not notice: peers match on the type name alone).

use ros2_client::MessageTypeName;
use rustdds::RepresentationIdentifier;
use serde::{Serialize, de::DeserializeOwned};

pub mod big_array;
pub mod builtin_interfaces;
pub mod geometry_msgs;
pub mod msg;
pub mod nav_msgs;
pub mod rcl_interfaces;
pub mod rosgraph_msgs;
pub mod sensor_msgs;
pub mod std_msgs;
pub mod tf2_msgs;
pub mod visualization_msgs;

/// A ROS 2 message type with its ROS identity.
///
/// Implemented by every message of this crate; the names give the ROS type
/// name (`sensor_msgs/msg/Range`) and the DDS type name
/// (`sensor_msgs::msg::dds_::Range_`) that ROS 2 peers match on.
pub trait RosMessage: ros2_client::Message {
    /// The ROS package, e.g. `"sensor_msgs"`.
    const PACKAGE: &'static str;
    /// The message name inside its package, e.g. `"Range"`.
    const NAME: &'static str;
    /// The constants that the `.msg` file declares, in its order.
    const CONSTANTS: &'static [Constant] = &[];

    /// The type name that ros2-client wants when creating a topic.
    fn type_name() -> MessageTypeName {
        MessageTypeName::new(Self::PACKAGE, Self::NAME)
    }

    /// The ROS 2 type name as `ros2 topic list -t` shows it:
    /// `sensor_msgs/msg/Range`.
    fn ros_type_name() -> String {
        format!("{}/msg/{}", Self::PACKAGE, Self::NAME)
    }

    /// The DDS type name as rmw makes it: `sensor_msgs::msg::dds_::Range_`.
    fn dds_type_name() -> String {
        Self::type_name().dds_msg_type()
    }
}

/// A constant declared in a `.msg` file (`uint8 ULTRASOUND=0`), mirrored as
/// an associated `const` of the Rust type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constant {
    /// Constant name, upper case as in the `.msg` file.
    pub name: &'static str,
    /// Its `.msg` primitive type, e.g. `"uint8"`.
    pub ros_type: &'static str,
    /// Its value.
    pub value: ConstantValue,
}

/// The value of a [`Constant`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConstantValue {
    /// `bool`.
    Bool(bool),
    /// Any integer type.
    Int(i128),
    /// `float32` or `float64` (an `f32` widened exactly).
    Float(f64),
    /// `string`.
    Str(&'static str),
}

/// Implements [`RosMessage`] and `ros2_client::Message`, and declares the
/// message's constants as associated consts with their [`Constant`] list.
macro_rules! ros_message {
    ($ty:ident, $pkg:literal, $name:literal $(, { $($cname:ident : $cty:tt = $cval:expr),* $(,)? })?) => {
        impl ros2_client::Message for $ty {}

        $(
            #[allow(missing_docs)]
            impl $ty {
                $(pub const $cname: $crate::ros_message!(@rust $cty) = $cval;)*
            }
        )?

        impl $crate::RosMessage for $ty {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
            $(
                const CONSTANTS: &'static [$crate::Constant] = &[
                    $($crate::Constant {
                        name: stringify!($cname),
                        ros_type: $crate::ros_message!(@ros $cty),
                        value: $crate::ros_message!(@value $cty, $ty::$cname),
                    }),*
                ];
            )?
        }
    };
    (@rust u8) => { u8 };
    (@rust byte) => { u8 };
    (@rust i8) => { i8 };
    (@rust u16) => { u16 };
    (@rust i16) => { i16 };
    (@rust u32) => { u32 };
    (@rust i32) => { i32 };
    (@rust u64) => { u64 };
    (@rust i64) => { i64 };
    (@rust f32) => { f32 };
    (@rust f64) => { f64 };
    (@rust bool) => { bool };
    (@rust str) => { &'static str };
    (@ros u8) => { "uint8" };
    (@ros byte) => { "byte" };
    (@ros i8) => { "int8" };
    (@ros u16) => { "uint16" };
    (@ros i16) => { "int16" };
    (@ros u32) => { "uint32" };
    (@ros i32) => { "int32" };
    (@ros u64) => { "uint64" };
    (@ros i64) => { "int64" };
    (@ros f32) => { "float32" };
    (@ros f64) => { "float64" };
    (@ros bool) => { "bool" };
    (@ros str) => { "string" };
    (@value bool, $v:expr) => { $crate::ConstantValue::Bool($v) };
    (@value str, $v:expr) => { $crate::ConstantValue::Str($v) };
    (@value f32, $v:expr) => { $crate::ConstantValue::Float($v as f64) };
    (@value f64, $v:expr) => { $crate::ConstantValue::Float($v) };
    (@value $int:tt, $v:expr) => { $crate::ConstantValue::Int($v as i128) };
}
pub(crate) use ros_message;

/// Error of [`to_cdr`] / [`from_cdr`].
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    /// The CDR (de)serialiser refused the value or the bytes.
    #[error("CDR: {0}")]
    Cdr(#[from] rustdds::serialization::Error),
    /// The payload is shorter than its 4-byte encapsulation header.
    #[error("CDR payload of {0} bytes has no 4-byte encapsulation header")]
    NoHeader(usize),
    /// The encapsulation is neither CDR_LE nor CDR_BE (XCDR1, plain).
    #[error("unsupported CDR encapsulation {0:02x?} (want CDR_LE 00 01 or CDR_BE 00 00)")]
    Encapsulation([u8; 2]),
    /// Bytes were left over after the message.
    #[error("{extra} bytes left after a {used}-byte message")]
    Trailing {
        /// Bytes the message used.
        used: usize,
        /// Bytes left over (beyond at most 3 bytes of final padding).
        extra: usize,
    },
}

/// Serialises `value` as a DDS serialized payload the way ros2-client does:
/// the encapsulation header `00 01 00 00` (CDR little endian, XCDR1)
/// followed by the CDR body.
pub fn to_cdr<T: Serialize>(value: &T) -> Result<Vec<u8>, CdrError> {
    // Room for most messages at once (an odometry message is ~700 bytes).
    let mut bytes = Vec::with_capacity(1024);
    bytes.extend_from_slice(&RepresentationIdentifier::CDR_LE.to_bytes());
    bytes.extend_from_slice(&[0, 0]);
    rustdds::serialization::to_writer_with_rep_id(
        &mut bytes,
        value,
        RepresentationIdentifier::CDR_LE,
    )?;
    Ok(bytes)
}

/// Decodes a serialized payload (encapsulation header + CDR body, either
/// byte order) into `T`. Up to 3 trailing padding bytes are accepted, as
/// DDS implementations may pad the payload to a multiple of 4.
pub fn from_cdr<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CdrError> {
    if bytes.len() < 4 {
        return Err(CdrError::NoHeader(bytes.len()));
    }
    let rep = [bytes[0], bytes[1]];
    let rep_id =
        RepresentationIdentifier::from_bytes(&rep).map_err(|_| CdrError::Encapsulation(rep))?;
    if rep_id != RepresentationIdentifier::CDR_LE && rep_id != RepresentationIdentifier::CDR_BE {
        return Err(CdrError::Encapsulation(rep));
    }
    let body = &bytes[4..];
    let (value, used) =
        rustdds::serialization::deserialize_from_cdr_with_rep_id::<T>(body, rep_id)?;
    let extra = body.len() - used;
    if extra > 3 {
        return Err(CdrError::Trailing { used, extra });
    }
    Ok(value)
}
