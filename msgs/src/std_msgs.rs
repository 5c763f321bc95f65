//! `std_msgs`: header, scalar wrappers, colour and multi-arrays.

use serde::{Deserialize, Serialize};

use crate::{builtin_interfaces::Time, ros_message};

/// `std_msgs/msg/Header`: time stamp and coordinate frame of the data in a
/// message.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Header {
    /// Time the data was acquired (sim time when `use_sim_time`).
    pub stamp: Time,
    /// Frame the data is expressed in (REP-105: `base_link`, `odom`, one
    /// frame per sensor).
    pub frame_id: std::string::String,
}
ros_message!(Header, "std_msgs", "Header");

impl Header {
    /// A header with the given stamp and frame.
    pub fn new(stamp: Time, frame_id: impl Into<std::string::String>) -> Self {
        Header {
            stamp,
            frame_id: frame_id.into(),
        }
    }
}

/// `std_msgs/msg/Float32`: one `f32`, for scalar signals (e.g. dopamine).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Default)]
pub struct Float32 {
    /// The value.
    pub data: f32,
}
ros_message!(Float32, "std_msgs", "Float32");

/// `std_msgs/msg/Float64`: one `f64`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Default)]
pub struct Float64 {
    /// The value.
    pub data: f64,
}
ros_message!(Float64, "std_msgs", "Float64");

/// `std_msgs/msg/String`: one string.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct String {
    /// The text.
    pub data: std::string::String,
}
ros_message!(String, "std_msgs", "String");

/// `std_msgs/msg/ColorRGBA`: a colour, components in `[0, 1]`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Default)]
pub struct ColorRGBA {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Alpha (opacity).
    pub a: f32,
}
ros_message!(ColorRGBA, "std_msgs", "ColorRGBA");

/// `std_msgs/msg/MultiArrayDimension`: one dimension of a multi-array.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Eq, Default)]
pub struct MultiArrayDimension {
    /// Label of the dimension.
    pub label: std::string::String,
    /// Number of elements along it.
    pub size: u32,
    /// Stride (elements) of this dimension.
    pub stride: u32,
}
ros_message!(MultiArrayDimension, "std_msgs", "MultiArrayDimension");

/// `std_msgs/msg/MultiArrayLayout`: how a flat `data` array is shaped.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Eq, Default)]
pub struct MultiArrayLayout {
    /// The dimensions, outermost first.
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of `data`.
    pub data_offset: u32,
}
ros_message!(MultiArrayLayout, "std_msgs", "MultiArrayLayout");

/// `std_msgs/msg/Float64MultiArray`: what a ros2_control velocity
/// controller takes (one entry per joint, e.g. `[left, right]` wheel
/// velocities in rad/s).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Float64MultiArray {
    /// The shape of `data` (may be empty for a plain vector).
    pub layout: MultiArrayLayout,
    /// The values.
    pub data: Vec<f64>,
}
ros_message!(Float64MultiArray, "std_msgs", "Float64MultiArray");

impl Float64MultiArray {
    /// A one-dimensional array with an empty layout, as ros2_control's
    /// forward command controllers expect.
    pub fn from_vec(data: Vec<f64>) -> Self {
        Float64MultiArray {
            layout: MultiArrayLayout::default(),
            data,
        }
    }
}
