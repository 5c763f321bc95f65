//! Test tooling for [`snn_nav_msgs`], kept out of the production crate so
//! that no node links it (a dev-dependency only).
//!
//! * [`idl`]: a parser for ROS 2 `.msg` files, resolving a message into its
//!   wire layout and default value;
//! * [`reflect`]: the wire layout and values of a Rust message type, read
//!   through its serde impls;
//! * [`TypeInfo`] / [`all_types`]: every message type of `snn_nav_msgs`, for
//!   tests that walk over all of them.
//!
//! The tests built on them live in this crate's `tests/`:
//! `msg_definitions.rs` (the drift test: the `.msg` files in `msgs/msg/` and
//! `msgs/ros2/` are the source of truth, every Rust type must match field by
//! field) and `interop_cyclone.rs` (Rust ↔ Cyclone DDS, decoded field by
//! field; needs `scripts/setup-python.sh`).

use serde::de::DeserializeOwned;
use snn_nav_msgs::{
    Constant, RosMessage, builtin_interfaces, geometry_msgs, msg, nav_msgs, rcl_interfaces,
    rosgraph_msgs, sensor_msgs, std_msgs, tf2_msgs, visualization_msgs,
};

pub mod idl;
pub mod reflect;

/// Describes one message type of `snn_nav_msgs` for tools and tests that
/// walk over all of them (see [`all_types`]).
#[derive(Clone, Copy)]
pub struct TypeInfo {
    /// ROS package.
    pub package: &'static str,
    /// Message name.
    pub name: &'static str,
    /// The constants of the Rust type.
    pub constants: &'static [Constant],
    /// Reflects the Rust type's wire layout (see [`reflect::schema_of`]).
    pub schema: fn() -> Result<reflect::WireType, reflect::ReflectError>,
    /// Records `Default::default()` of the Rust type as a value tree.
    pub default_value: fn() -> Result<reflect::Value, reflect::ReflectError>,
}

impl std::fmt::Debug for TypeInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TypeInfo({}/msg/{})", self.package, self.name)
    }
}

impl TypeInfo {
    /// The [`TypeInfo`] of `T`.
    pub fn of<T>() -> Self
    where
        T: RosMessage + DeserializeOwned + Default + 'static,
    {
        TypeInfo {
            package: T::PACKAGE,
            name: T::NAME,
            constants: T::CONSTANTS,
            schema: reflect::schema_of::<T>,
            default_value: || reflect::record(&T::default()),
        }
    }
}

/// Every message type of `snn_nav_msgs`, standard ones first.
pub fn all_types() -> Vec<TypeInfo> {
    vec![
        TypeInfo::of::<builtin_interfaces::Time>(),
        TypeInfo::of::<builtin_interfaces::Duration>(),
        TypeInfo::of::<std_msgs::Header>(),
        TypeInfo::of::<std_msgs::Float32>(),
        TypeInfo::of::<std_msgs::Float64>(),
        TypeInfo::of::<std_msgs::String>(),
        TypeInfo::of::<std_msgs::ColorRGBA>(),
        TypeInfo::of::<std_msgs::MultiArrayDimension>(),
        TypeInfo::of::<std_msgs::MultiArrayLayout>(),
        TypeInfo::of::<std_msgs::Float64MultiArray>(),
        TypeInfo::of::<geometry_msgs::Vector3>(),
        TypeInfo::of::<geometry_msgs::Point>(),
        TypeInfo::of::<geometry_msgs::Quaternion>(),
        TypeInfo::of::<geometry_msgs::Pose>(),
        TypeInfo::of::<geometry_msgs::PoseWithCovariance>(),
        TypeInfo::of::<geometry_msgs::Twist>(),
        TypeInfo::of::<geometry_msgs::TwistStamped>(),
        TypeInfo::of::<geometry_msgs::TwistWithCovariance>(),
        TypeInfo::of::<geometry_msgs::Transform>(),
        TypeInfo::of::<geometry_msgs::TransformStamped>(),
        TypeInfo::of::<tf2_msgs::TFMessage>(),
        TypeInfo::of::<nav_msgs::Odometry>(),
        TypeInfo::of::<sensor_msgs::Range>(),
        TypeInfo::of::<sensor_msgs::LaserScan>(),
        TypeInfo::of::<sensor_msgs::Image>(),
        TypeInfo::of::<sensor_msgs::CompressedImage>(),
        TypeInfo::of::<visualization_msgs::UVCoordinate>(),
        TypeInfo::of::<visualization_msgs::MeshFile>(),
        TypeInfo::of::<visualization_msgs::Marker>(),
        TypeInfo::of::<visualization_msgs::MarkerArray>(),
        TypeInfo::of::<rosgraph_msgs::Clock>(),
        TypeInfo::of::<rcl_interfaces::Log>(),
        TypeInfo::of::<msg::ColourReading>(),
        TypeInfo::of::<msg::EpisodeEvent>(),
        TypeInfo::of::<msg::Reward>(),
        TypeInfo::of::<msg::GroupWeights>(),
        TypeInfo::of::<msg::SpikeCounts>(),
    ]
}
