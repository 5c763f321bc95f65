//! `visualization_msgs`: markers for RViz and Foxglove (the arena,
//! obstacles, target and path in recordings).

use serde::{Deserialize, Serialize};

use crate::{
    builtin_interfaces::Duration,
    geometry_msgs::{Point, Pose, Vector3},
    ros_message,
    sensor_msgs::CompressedImage,
    std_msgs::{ColorRGBA, Header},
};

/// `visualization_msgs/msg/UVCoordinate`: a texture coordinate.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Default)]
pub struct UVCoordinate {
    /// u.
    pub u: f32,
    /// v.
    pub v: f32,
}
ros_message!(UVCoordinate, "visualization_msgs", "UVCoordinate");

/// `visualization_msgs/msg/MeshFile`: a mesh carried in the marker.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct MeshFile {
    /// File name (its extension names the format).
    pub filename: String,
    /// File contents.
    pub data: Vec<u8>,
}
ros_message!(MeshFile, "visualization_msgs", "MeshFile");

/// `visualization_msgs/msg/Marker`: one shape (Jazzy layout, with the
/// texture and mesh fields).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Marker {
    /// Stamp and frame of `pose`.
    pub header: Header,
    /// Namespace; (`ns`, `id`) names the marker.
    pub ns: String,
    /// Id inside `ns`.
    pub id: i32,
    /// Shape: [`Marker::CUBE`], [`Marker::LINE_STRIP`], ...
    #[serde(rename = "type")]
    pub type_: i32,
    /// [`Marker::ADD`], [`Marker::DELETE`] or [`Marker::DELETEALL`].
    pub action: i32,
    /// Pose of the shape in `header.frame_id`.
    pub pose: Pose,
    /// Size [m] (per shape: side lengths, line width, ...).
    pub scale: Vector3,
    /// Colour.
    pub color: ColorRGBA,
    /// How long the marker lasts (0: forever).
    pub lifetime: Duration,
    /// Whether the marker follows its frame when that moves.
    pub frame_locked: bool,
    /// Points of line, list and point shapes.
    pub points: Vec<Point>,
    /// Per-point colours (empty: `color`).
    pub colors: Vec<ColorRGBA>,
    /// Texture URI.
    pub texture_resource: String,
    /// Texture image.
    pub texture: CompressedImage,
    /// Texture coordinates.
    pub uv_coordinates: Vec<UVCoordinate>,
    /// Text of [`Marker::TEXT_VIEW_FACING`].
    pub text: String,
    /// Mesh URI of [`Marker::MESH_RESOURCE`].
    pub mesh_resource: String,
    /// Embedded mesh.
    pub mesh_file: MeshFile,
    /// Whether a mesh uses its own materials.
    pub mesh_use_embedded_materials: bool,
}
ros_message!(Marker, "visualization_msgs", "Marker", {
    ARROW: i32 = 0,
    CUBE: i32 = 1,
    SPHERE: i32 = 2,
    CYLINDER: i32 = 3,
    LINE_STRIP: i32 = 4,
    LINE_LIST: i32 = 5,
    CUBE_LIST: i32 = 6,
    SPHERE_LIST: i32 = 7,
    POINTS: i32 = 8,
    TEXT_VIEW_FACING: i32 = 9,
    MESH_RESOURCE: i32 = 10,
    TRIANGLE_LIST: i32 = 11,
    ADD: i32 = 0,
    MODIFY: i32 = 0,
    DELETE: i32 = 2,
    DELETEALL: i32 = 3,
});

/// `visualization_msgs/msg/MarkerArray`: several markers at once.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct MarkerArray {
    /// The markers.
    pub markers: Vec<Marker>,
}
ros_message!(MarkerArray, "visualization_msgs", "MarkerArray");
