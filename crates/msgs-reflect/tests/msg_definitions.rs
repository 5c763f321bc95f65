//! Drift test: every Rust message type against its `.msg` definition.
//!
//! The `.msg` files are the source of truth: `msgs/msg/*.msg` (this
//! package, `snn_nav_msgs`) and `msgs/ros2/<pkg>/msg/*.msg` (our copies of
//! the standard Jazzy definitions). For every message this test compares,
//! with the Rust type reflected through serde (`snn_nav_msgs_reflect::reflect`):
//! field names, order and wire types (nested messages expanded), the
//! constants (names, types, values) and the default values. It fails if
//! anyone renames, reorders, retypes, adds or removes a field on either side,
//! or adds a message on one side only.

use std::path::{Path, PathBuf};

use snn_nav_msgs::{ConstantValue, RosMessage, sensor_msgs::Range};
use snn_nav_msgs_reflect::{
    TypeInfo, all_types,
    idl::{BaseType, Literal, MessageSet, MessageSpec},
    reflect::Value,
};

/// The `msgs/` folder: the `snn_nav_msgs` interface package and the
/// `snn-nav-msgs` crate.
fn msgs_dir() -> PathBuf {
    snn_nav_testkit::repo_root().join("msgs")
}

fn load_all() -> MessageSet {
    let mut set = MessageSet::new();
    let own = set
        .load_dir("snn_nav_msgs", &msgs_dir().join("msg"))
        .unwrap_or_else(|e| panic!("msgs/msg: {e}"));
    assert!(
        own >= 5,
        "expected the 5 snn_nav_msgs messages in msgs/msg, found {own}"
    );
    let std = set
        .load_tree(&msgs_dir().join("ros2"))
        .unwrap_or_else(|e| panic!("msgs/ros2: {e}"));
    assert!(
        std >= 21,
        "expected the standard messages in msgs/ros2, found {std}"
    );
    set
}

/// Every difference between a Rust type and the message set, as text.
fn problems_of(info: &TypeInfo, set: &MessageSet) -> Vec<String> {
    let name = format!("{}/msg/{}", info.package, info.name);
    let Some(spec) = set.get(info.package, info.name) else {
        return vec![format!("{name}: Rust type without a .msg file")];
    };
    let mut problems = Vec::new();
    let expected = match set.wire_type(info.package, info.name) {
        Ok(t) => t,
        Err(e) => return vec![format!("{name}: {e}")],
    };
    match (info.schema)() {
        Ok(actual) => problems.extend(
            expected
                .diff(&actual)
                .into_iter()
                .map(|d| format!("{name}: {d}")),
        ),
        Err(e) => problems.push(format!("{name}: cannot reflect the Rust type: {e}")),
    }
    // Defaults only mean something once the layouts agree.
    if problems.is_empty() {
        match (
            set.default_value(info.package, info.name),
            (info.default_value)(),
        ) {
            (Ok(want), Ok(got)) => {
                if let Some(d) = value_diff(&want, &got, "") {
                    problems.push(format!(
                        "{name}: Default::default() differs from the .msg defaults: {d}"
                    ));
                }
            }
            (Err(e), _) => problems.push(format!("{name}: {e}")),
            (_, Err(e)) => problems.push(format!("{name}: cannot record Default::default(): {e}")),
        }
    }
    problems.extend(
        constant_problems(info, spec)
            .into_iter()
            .map(|p| format!("{name}: {p}")),
    );
    problems
}

/// The first difference between two values, naming its field path.
fn value_diff(want: &Value, got: &Value, path: &str) -> Option<String> {
    match (want, got) {
        (Value::Struct { fields: w, .. }, Value::Struct { fields: g, .. })
            if w.len() == g.len() =>
        {
            w.iter()
                .zip(g)
                .find_map(|((name, wv), (_, gv))| value_diff(wv, gv, &format!("{path}.{name}")))
        }
        (Value::Array(w), Value::Array(g)) | (Value::Sequence(w), Value::Sequence(g))
            if w.len() == g.len() =>
        {
            w.iter()
                .zip(g)
                .enumerate()
                .find_map(|(i, (wv, gv))| value_diff(wv, gv, &format!("{path}[{i}]")))
        }
        (w, g) if w == g => None,
        (w, g) => Some(format!(
            "'{}' is {g:?} in Rust, {w:?} by the .msg",
            path.trim_start_matches('.')
        )),
    }
}

fn constant_problems(info: &TypeInfo, spec: &MessageSpec) -> Vec<String> {
    let mut problems = Vec::new();
    let msg_names: Vec<&str> = spec.constants.iter().map(|c| c.name.as_str()).collect();
    let rust_names: Vec<&str> = info.constants.iter().map(|c| c.name).collect();
    if msg_names != rust_names {
        problems.push(format!(
            "constants are {msg_names:?} in the .msg but {rust_names:?} in Rust"
        ));
        return problems;
    }
    for (c, r) in spec.constants.iter().zip(info.constants) {
        let msg_type = c.ty.to_string();
        if msg_type != r.ros_type {
            problems.push(format!(
                "constant {} is {msg_type} in the .msg but {} in Rust",
                c.name, r.ros_type
            ));
        }
        let same = match (&c.value, &r.value) {
            (Literal::Int(a), ConstantValue::Int(b)) => a == b,
            (Literal::Bool(a), ConstantValue::Bool(b)) => a == b,
            (Literal::Str(a), ConstantValue::Str(b)) => a == b,
            // A float32 constant is the .msg literal rounded to f32.
            (Literal::Float(a), ConstantValue::Float(b)) if r.ros_type == "float32" => {
                f64::from(*a as f32) == *b
            }
            (Literal::Float(a), ConstantValue::Float(b)) => a == b,
            _ => false,
        };
        if !same {
            problems.push(format!(
                "constant {} is {:?} in the .msg but {:?} in Rust",
                c.name, c.value, r.value
            ));
        }
    }
    problems
}

#[test]
fn every_rust_type_matches_its_msg_file() {
    let set = load_all();
    let problems: Vec<String> = all_types()
        .iter()
        .flat_map(|info| problems_of(info, &set))
        .collect();
    assert!(
        problems.is_empty(),
        "Rust types drifted from the .msg files:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn every_msg_file_has_a_rust_type() {
    let set = load_all();
    let types = all_types();
    let missing: Vec<String> = set
        .iter()
        .filter(|spec| {
            !types
                .iter()
                .any(|t| t.package == spec.package && t.name == spec.name)
        })
        .map(|spec| {
            format!(
                "{} ({})",
                spec.full_name(),
                set.path(&spec.package, &spec.name).unwrap().display()
            )
        })
        .collect();
    assert!(
        missing.is_empty(),
        ".msg files without a Rust type in all_types(): {missing:?}"
    );
    let mut names: Vec<_> = types.iter().map(|t| (t.package, t.name)).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), types.len(), "all_types() lists a type twice");
}

/// Rewrites one line of a message's `.msg` text and returns what the
/// comparison reports: proves the test above fails on each kind of drift.
fn problems_after_edit(package: &str, name: &str, edit: impl Fn(&str) -> String) -> Vec<String> {
    let set = load_all();
    let path = set.path(package, name).unwrap().to_owned();
    let text = std::fs::read_to_string(&path).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text, "the edit of {name}.msg changed nothing");
    let mut mutated = MessageSet::new();
    for spec in set.iter() {
        if spec.package == package && spec.name == name {
            mutated
                .insert(MessageSpec::parse(package, name, &edited).unwrap())
                .unwrap();
        } else {
            mutated.insert(spec.clone()).unwrap();
        }
    }
    let info = all_types()
        .into_iter()
        .find(|t| t.package == package && t.name == name)
        .unwrap();
    problems_of(&info, &mutated)
}

#[test]
fn the_comparison_catches_each_kind_of_drift() {
    let cases: [(&str, &str, &str, &str, &str); 9] = [
        (
            "retyped",
            "sensor_msgs",
            "Range",
            "float32 variance",
            "float64 variance",
        ),
        (
            "renamed",
            "sensor_msgs",
            "Range",
            "float32 variance",
            "float32 varianc",
        ),
        ("removed", "sensor_msgs", "Range", "float32 variance", ""),
        (
            "added",
            "sensor_msgs",
            "Range",
            "float32 variance",
            "float32 variance\nfloat32 extra",
        ),
        (
            "reordered",
            "snn_nav_msgs",
            "ColourReading",
            "float32 min_range\n",
            "",
        ),
        (
            "array size",
            "geometry_msgs",
            "PoseWithCovariance",
            "float64[36]",
            "float64[35]",
        ),
        (
            "nested type",
            "nav_msgs",
            "Odometry",
            "geometry_msgs/TwistWithCovariance twist",
            "geometry_msgs/Twist twist",
        ),
        (
            "constant",
            "snn_nav_msgs",
            "Reward",
            "uint8 SHAPING=4",
            "uint8 SHAPING=5",
        ),
        (
            "default",
            "geometry_msgs",
            "Quaternion",
            "float64 w 1",
            "float64 w 0",
        ),
    ];
    for (what, package, name, from, to) in cases {
        let problems = problems_after_edit(package, name, |text| {
            if what == "reordered" {
                // Move min_range after max_range.
                let without = text.replacen(from, to, 1);
                without.replacen(
                    "float32 max_range\n",
                    "float32 max_range\nfloat32 min_range\n",
                    1,
                )
            } else {
                text.replacen(from, to, 1)
            }
        });
        assert!(
            !problems.is_empty(),
            "a {what} field in {package}/{name} went unnoticed"
        );
    }
    // The unedited files compare clean (so the failures above are the edits').
    let set = load_all();
    let range = all_types().into_iter().find(|t| t.name == "Range").unwrap();
    assert_eq!(problems_of(&range, &set), Vec::<String>::new());
}

#[test]
fn ros_and_dds_type_names() {
    assert_eq!(Range::ros_type_name(), "sensor_msgs/msg/Range");
    assert_eq!(Range::dds_type_name(), "sensor_msgs::msg::dds_::Range_");
    assert_eq!(
        snn_nav_msgs::msg::ColourReading::dds_type_name(),
        "snn_nav_msgs::msg::dds_::ColourReading_"
    );
    assert_eq!(
        snn_nav_msgs::std_msgs::String::dds_type_name(),
        "std_msgs::msg::dds_::String_"
    );
    assert_eq!(Range::ULTRASOUND, 0);
    assert_eq!(Range::INFRARED, 1);
}

#[test]
fn own_messages_are_documented() {
    let mut set = MessageSet::new();
    set.load_dir("snn_nav_msgs", &msgs_dir().join("msg"))
        .unwrap();
    let mut undocumented = Vec::new();
    for spec in set.iter() {
        if spec.comments.is_empty() {
            undocumented.push(format!("{}: no file-level comment", spec.name));
        }
        for f in &spec.fields {
            if f.comments.is_empty() {
                undocumented.push(format!("{}.{}", spec.name, f.name));
            }
        }
        for c in &spec.constants {
            if c.comments.is_empty() {
                undocumented.push(format!("{}.{}", spec.name, c.name));
            }
        }
    }
    assert!(
        undocumented.is_empty(),
        "undocumented .msg elements: {undocumented:?}"
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The ROS 2 interface package builds what `msg/` holds and depends on
/// every package its messages use.
#[test]
fn interface_package_lists_every_message_and_dependency() {
    let dir = msgs_dir();
    let mut set = MessageSet::new();
    set.load_dir("snn_nav_msgs", &dir.join("msg")).unwrap();
    let cmake = read(&dir.join("CMakeLists.txt"));
    let package_xml = read(&dir.join("package.xml"));
    assert!(package_xml.contains("<name>snn_nav_msgs</name>"));
    assert!(package_xml.contains(r#"<package format="3">"#));
    assert!(package_xml.contains("<buildtool_depend>rosidl_default_generators</buildtool_depend>"));
    assert!(package_xml.contains("<exec_depend>rosidl_default_runtime</exec_depend>"));
    assert!(package_xml.contains("<member_of_group>rosidl_interface_packages</member_of_group>"));

    let generate = cmake
        .split("rosidl_generate_interfaces(")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .expect("CMakeLists.txt calls rosidl_generate_interfaces");
    let mut listed: Vec<String> = generate
        .split_whitespace()
        .filter_map(|w| w.trim_matches('"').strip_prefix("msg/").map(str::to_owned))
        .collect();
    listed.sort();
    let mut files: Vec<String> = set.iter().map(|s| format!("{}.msg", s.name)).collect();
    files.sort();
    assert_eq!(
        listed, files,
        "rosidl_generate_interfaces must list exactly msg/*.msg"
    );

    let dependencies: Vec<&str> = generate
        .split("DEPENDENCIES")
        .nth(1)
        .map(|s| s.split_whitespace().collect())
        .unwrap_or_default();
    for spec in set.iter() {
        for field in &spec.fields {
            if let BaseType::Message { package, .. } = &field.ty.base
                && package != "snn_nav_msgs"
            {
                assert!(
                    dependencies.contains(&package.as_str()),
                    "{}.{} uses {package}: add it to DEPENDENCIES in CMakeLists.txt",
                    spec.name,
                    field.name
                );
                assert!(
                    package_xml.contains(&format!("<depend>{package}</depend>")),
                    "{}.{} uses {package}: add <depend>{package}</depend> to package.xml",
                    spec.name,
                    field.name
                );
                assert!(
                    cmake.contains(&format!("find_package({package} REQUIRED)")),
                    "add find_package({package} REQUIRED) to CMakeLists.txt"
                );
            }
        }
    }
}
