//! `ros2msg` schemas built from the project's `.msg` files (`msgs/msg/`
//! and `msgs/ros2/<pkg>/msg/`), as rosbag2 writes them: the message's own
//! `.msg` text, then every message it depends on (depth first, each once)
//! after a line of 80 `=` and a `MSG: pkg/Type` line.

use std::collections::BTreeSet;

/// One `.msg` file compiled in: (package, message name, text).
type Definition = (&'static str, &'static str, &'static str);

macro_rules! definitions {
    ($(($pkg:literal, $name:literal, $path:literal)),* $(,)?) => {
        &[$(($pkg, $name, include_str!(concat!("../../../msgs/", $path)))),*]
    };
}

/// Every `.msg` definition the recorder may need.
const DEFINITIONS: &[Definition] = definitions![
    ("snn_nav_msgs", "ColourReading", "msg/ColourReading.msg"),
    ("snn_nav_msgs", "EpisodeEvent", "msg/EpisodeEvent.msg"),
    ("snn_nav_msgs", "GroupWeights", "msg/GroupWeights.msg"),
    ("snn_nav_msgs", "Reward", "msg/Reward.msg"),
    ("snn_nav_msgs", "SpikeCounts", "msg/SpikeCounts.msg"),
    (
        "builtin_interfaces",
        "Duration",
        "ros2/builtin_interfaces/msg/Duration.msg"
    ),
    (
        "builtin_interfaces",
        "Time",
        "ros2/builtin_interfaces/msg/Time.msg"
    ),
    ("geometry_msgs", "Point", "ros2/geometry_msgs/msg/Point.msg"),
    ("geometry_msgs", "Pose", "ros2/geometry_msgs/msg/Pose.msg"),
    (
        "geometry_msgs",
        "PoseWithCovariance",
        "ros2/geometry_msgs/msg/PoseWithCovariance.msg"
    ),
    (
        "geometry_msgs",
        "Quaternion",
        "ros2/geometry_msgs/msg/Quaternion.msg"
    ),
    (
        "geometry_msgs",
        "Transform",
        "ros2/geometry_msgs/msg/Transform.msg"
    ),
    (
        "geometry_msgs",
        "TransformStamped",
        "ros2/geometry_msgs/msg/TransformStamped.msg"
    ),
    ("geometry_msgs", "Twist", "ros2/geometry_msgs/msg/Twist.msg"),
    (
        "geometry_msgs",
        "TwistStamped",
        "ros2/geometry_msgs/msg/TwistStamped.msg"
    ),
    (
        "geometry_msgs",
        "TwistWithCovariance",
        "ros2/geometry_msgs/msg/TwistWithCovariance.msg"
    ),
    (
        "geometry_msgs",
        "Vector3",
        "ros2/geometry_msgs/msg/Vector3.msg"
    ),
    ("nav_msgs", "Odometry", "ros2/nav_msgs/msg/Odometry.msg"),
    ("rcl_interfaces", "Log", "ros2/rcl_interfaces/msg/Log.msg"),
    ("rosgraph_msgs", "Clock", "ros2/rosgraph_msgs/msg/Clock.msg"),
    (
        "sensor_msgs",
        "CompressedImage",
        "ros2/sensor_msgs/msg/CompressedImage.msg"
    ),
    ("sensor_msgs", "Image", "ros2/sensor_msgs/msg/Image.msg"),
    ("sensor_msgs", "Range", "ros2/sensor_msgs/msg/Range.msg"),
    ("std_msgs", "ColorRGBA", "ros2/std_msgs/msg/ColorRGBA.msg"),
    ("std_msgs", "Float32", "ros2/std_msgs/msg/Float32.msg"),
    ("std_msgs", "Float64", "ros2/std_msgs/msg/Float64.msg"),
    (
        "std_msgs",
        "Float64MultiArray",
        "ros2/std_msgs/msg/Float64MultiArray.msg"
    ),
    ("std_msgs", "Header", "ros2/std_msgs/msg/Header.msg"),
    (
        "std_msgs",
        "MultiArrayDimension",
        "ros2/std_msgs/msg/MultiArrayDimension.msg"
    ),
    (
        "std_msgs",
        "MultiArrayLayout",
        "ros2/std_msgs/msg/MultiArrayLayout.msg"
    ),
    ("std_msgs", "String", "ros2/std_msgs/msg/String.msg"),
    ("tf2_msgs", "TFMessage", "ros2/tf2_msgs/msg/TFMessage.msg"),
    (
        "visualization_msgs",
        "Marker",
        "ros2/visualization_msgs/msg/Marker.msg"
    ),
    (
        "visualization_msgs",
        "MarkerArray",
        "ros2/visualization_msgs/msg/MarkerArray.msg"
    ),
    (
        "visualization_msgs",
        "MeshFile",
        "ros2/visualization_msgs/msg/MeshFile.msg"
    ),
    (
        "visualization_msgs",
        "UVCoordinate",
        "ros2/visualization_msgs/msg/UVCoordinate.msg"
    ),
];

/// The `.msg` primitive types (no dependency).
const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
];

/// A schema could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SchemaError {
    /// No `.msg` file for a message (or one it depends on).
    #[error("no .msg definition of {0} (msgs/msg or msgs/ros2/<pkg>/msg)")]
    Unknown(String),
}

/// The `.msg` text of `pkg/Name`.
pub fn definition(package: &str, name: &str) -> Option<&'static str> {
    DEFINITIONS
        .iter()
        .find(|d| d.0 == package && d.1 == name)
        .map(|d| d.2)
}

/// The messages that the fields of `text` (of package `package`) name,
/// in field order, as (package, name).
fn field_types(package: &str, text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        let Some(ty) = line.split_whitespace().next() else {
            continue;
        };
        // A constant (`int32 ADD=0`) has a primitive type anyway.
        let ty = ty.split(['[', '<']).next().unwrap_or(ty);
        if PRIMITIVES.contains(&ty) {
            continue;
        }
        let parts: Vec<&str> = ty.split('/').collect();
        let dep = match parts.as_slice() {
            [name] if *name == "Header" => ("std_msgs".to_string(), "Header".to_string()),
            [name] => (package.to_string(), name.to_string()),
            [pkg, name] | [pkg, "msg", name] => (pkg.to_string(), name.to_string()),
            _ => continue,
        };
        out.push(dep);
    }
    out
}

/// The `ros2msg` schema of `pkg/Name`: its `.msg` text and every
/// dependency's, as rosbag2 writes them into MCAP.
pub fn ros2msg(package: &str, name: &str) -> Result<String, SchemaError> {
    let full = |p: &str, n: &str| format!("{p}/msg/{n}");
    let text =
        definition(package, name).ok_or_else(|| SchemaError::Unknown(full(package, name)))?;
    let mut schema = text.trim_end().to_string();
    let mut seen = BTreeSet::new();
    let mut stack: Vec<(String, String)> = field_types(package, text);
    stack.reverse();
    while let Some((p, n)) = stack.pop() {
        if !seen.insert((p.clone(), n.clone())) {
            continue;
        }
        let dep = definition(&p, &n).ok_or_else(|| SchemaError::Unknown(full(&p, &n)))?;
        schema.push_str(
            "\n================================================================================\n",
        );
        schema.push_str(&format!("MSG: {p}/{n}\n"));
        schema.push_str(dep.trim_end());
        let mut more = field_types(&p, dep);
        more.reverse();
        stack.extend(more);
    }
    schema.push('\n');
    Ok(schema)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odometry_lists_each_dependency_once_with_its_msg_text() {
        let s = ros2msg("nav_msgs", "Odometry").unwrap();
        assert!(s.starts_with(definition("nav_msgs", "Odometry").unwrap().trim_end()));
        for dep in [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
        ] {
            assert_eq!(
                s.matches(&format!("\nMSG: {dep}\n")).count(),
                1,
                "{dep} in\n{s}"
            );
        }
        // Time is Header's dependency: it comes after Header (depth first).
        assert!(
            s.find("MSG: std_msgs/Header").unwrap()
                < s.find("MSG: builtin_interfaces/Time").unwrap()
        );
    }

    #[test]
    fn every_definition_resolves() {
        for (p, n, _) in DEFINITIONS {
            ros2msg(p, n).unwrap_or_else(|e| panic!("{p}/{n}: {e}"));
        }
        assert!(
            matches!(ros2msg("foo_msgs", "Bar"), Err(SchemaError::Unknown(s)) if s == "foo_msgs/msg/Bar")
        );
    }
}
