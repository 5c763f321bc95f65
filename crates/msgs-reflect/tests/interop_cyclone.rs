//! Interop with a real, independent DDS peer that decodes field by field:
//! Cyclone DDS (PyPI `cyclonedds`) driven by `scripts/ros2_inspect.py`,
//! which builds its types from the `.msg` files.
//!
//! * Rust → Cyclone: a ros2-client publisher (loopback participant) sends
//!   one sample of each type; `ros2_inspect.py echo --json --once` must
//!   decode every field to the value sent, and `list -t` must show the ROS
//!   topic and type names.
//! * Cyclone → Rust: `ros2_inspect.py pub` sends messages that ros2-client
//!   subscribers must decode.
//!
//! Needs `.venv/` (run `scripts/setup-python.sh`). Everything stays on
//! 127.0.0.1 (the tool's default Cyclone configuration is loopback-only) in
//! this test's own DDS domains (151, 152). Every wait is bounded.

use std::{
    net::Ipv4Addr,
    thread,
    time::{Duration, Instant},
};

use ros2_client::{
    Context, Name, Node, NodeName, NodeOptions, Publisher, QosProfile, Subscription,
    qos::{Durability, History, WhenFull},
};
use serde::{Serialize, de::DeserializeOwned};
use serde_json::Value as Json;
use snn_nav_msgs::{
    RosMessage,
    builtin_interfaces::Time,
    geometry_msgs::{
        Point, Pose, PoseWithCovariance, Quaternion, Twist, TwistStamped, TwistWithCovariance,
        Vector3,
    },
    msg::{ColourReading, EpisodeEvent, GroupWeights, Reward, SpikeCounts},
    nav_msgs::Odometry,
    rosgraph_msgs::Clock,
    sensor_msgs::Range,
    std_msgs::{
        ColorRGBA, Float32, Float64MultiArray, Header, MultiArrayDimension, MultiArrayLayout,
    },
};
use snn_nav_msgs_reflect::reflect::{Value, record};
use snn_nav_testkit::{Running, inspect};

const RUST_TO_CYCLONE_DOMAIN: u16 = 151;
const CYCLONE_TO_RUST_DOMAIN: u16 = 152;
/// Upper bound for any one wait in this test.
const TIMEOUT: Duration = Duration::from_secs(20);

/// A ros2-client node on a participant limited to 127.0.0.1.
fn loopback_node(domain: u16, name: &str) -> Node {
    let participant = rustdds::DomainParticipantBuilder::new(domain)
        .with_only_networks([Ipv4Addr::LOCALHOST])
        .build()
        .expect("loopback DomainParticipant");
    let context = Context::from_domain_participant(participant).expect("ros2-client Context");
    context
        .new_node(
            NodeName::new("/", name).unwrap(),
            NodeOptions::new().enable_rosout(false),
        )
        .expect("node")
}

fn sensor_qos() -> QosProfile {
    QosProfile::subscription_default().history(History::KeepLast { depth: 5 })
}

fn reliable_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .history(History::KeepLast { depth: 10 })
}

fn latched_qos() -> QosProfile {
    reliable_qos().durability(Durability::TransientLocal)
}

fn publisher<M: RosMessage + Serialize>(
    node: &mut Node,
    topic: &str,
    qos: QosProfile,
) -> Publisher<M> {
    let topic = node
        .create_topic(&Name::parse(topic).unwrap(), M::type_name(), &qos)
        .expect("topic");
    node.create_publisher(&topic, Some(qos)).expect("publisher")
}

fn subscription<M: RosMessage + DeserializeOwned + 'static>(
    node: &mut Node,
    topic: &str,
    qos: QosProfile,
) -> Subscription<M> {
    let topic = node
        .create_topic(&Name::parse(topic).unwrap(), M::type_name(), &qos)
        .expect("topic");
    node.create_subscription(&topic, Some(qos))
        .expect("subscription")
}

/// Compares what Cyclone decoded (JSON from `echo --json`) with what was
/// sent, field by field, with the precision of each field's type.
fn compare(expected: &Value, actual: &Json, path: &str, problems: &mut Vec<String>) {
    let mut fail = |why: String| problems.push(format!("{path}: {why}"));
    let non_finite = |x: f64| {
        if x.is_nan() {
            "nan"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        }
    };
    match (expected, actual) {
        (Value::Struct { fields, .. }, Json::Object(map)) => {
            let want: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
            let mut got: Vec<&str> = map.keys().map(String::as_str).collect();
            let mut want_sorted = want.clone();
            want_sorted.sort();
            got.sort();
            if want_sorted != got {
                fail(format!("fields {got:?}, want {want:?}"));
                return;
            }
            for (name, value) in fields {
                let sub = if path.is_empty() {
                    name.clone()
                } else {
                    format!("{path}.{name}")
                };
                compare(value, &map[name], &sub, problems);
            }
        }
        (Value::Array(items) | Value::Sequence(items), Json::Array(got)) => {
            if items.len() != got.len() {
                fail(format!("{} elements, want {}", got.len(), items.len()));
                return;
            }
            for (i, (e, a)) in items.iter().zip(got).enumerate() {
                compare(e, a, &format!("{path}[{i}]"), problems);
            }
        }
        (Value::Float32(x), Json::String(s)) if !x.is_finite() => {
            if s != non_finite(f64::from(*x)) {
                fail(format!("{s}, want {x}"));
            }
        }
        (Value::Float64(x), Json::String(s)) if !x.is_finite() => {
            if s != non_finite(*x) {
                fail(format!("{s}, want {x}"));
            }
        }
        // A float32 arrives as its shortest decimal: exact once read as f32.
        (Value::Float32(x), Json::Number(n)) => {
            if n.as_f64().map(|v| v as f32) != Some(*x) {
                fail(format!("{n}, want {x} (float32)"));
            }
        }
        (Value::Float64(x), Json::Number(n)) => {
            if n.as_f64() != Some(*x) {
                fail(format!("{n}, want {x} (float64)"));
            }
        }
        (Value::String(s), Json::String(got)) => {
            if s != got {
                fail(format!("{got:?}, want {s:?}"));
            }
        }
        (Value::Bool(b), Json::Bool(got)) => {
            if b != got {
                fail(format!("{got}, want {b}"));
            }
        }
        (int, Json::Number(n)) => {
            let want: Option<i128> = match int {
                Value::Int8(v) => Some((*v).into()),
                Value::UInt8(v) => Some((*v).into()),
                Value::Int16(v) => Some((*v).into()),
                Value::UInt16(v) => Some((*v).into()),
                Value::Int32(v) => Some((*v).into()),
                Value::UInt32(v) => Some((*v).into()),
                Value::Int64(v) => Some((*v).into()),
                Value::UInt64(v) => Some((*v).into()),
                _ => None,
            };
            let got = n
                .as_i64()
                .map(i128::from)
                .or_else(|| n.as_u64().map(i128::from));
            if want.is_none() || want != got {
                fail(format!("{n}, want {int:?}"));
            }
        }
        (e, a) => fail(format!("{a}, want {e:?}")),
    }
}

fn stamp(sec: i32, nanosec: u32, frame: &str) -> Header {
    Header::new(Time { sec, nanosec }, frame)
}

/// One topic of the Rust → Cyclone test: its sample, how to publish it, and
/// the echo decoding it.
struct Case {
    topic: &'static str,
    ros_type: String,
    expected: Value,
    /// Publishes the sample; owns the publisher, so it lives as long as
    /// the case (a dropped writer is undeclared, taking latched data along).
    publish: Box<dyn Fn()>,
    /// Publish again and again until read (else once, before any reader).
    repeat: bool,
    echo: Option<Running>,
}

fn case<M>(node: &mut Node, topic: &'static str, qos: QosProfile, sample: M, repeat: bool) -> Case
where
    M: RosMessage + Serialize + Clone + std::fmt::Debug + 'static,
{
    let publisher = publisher::<M>(node, topic, qos);
    let expected = record(&sample).unwrap();
    let publish: Box<dyn Fn()> = Box::new(move || {
        publisher.publish(sample.clone()).expect("publish");
    });
    if !repeat {
        // Latched: published once, before any reader exists.
        publish();
    }
    Case {
        topic,
        ros_type: M::ros_type_name(),
        expected,
        publish,
        repeat,
        echo: None,
    }
}

#[test]
fn rust_publishers_are_decoded_by_cyclone_field_by_field() {
    let started = Instant::now();
    let domain = RUST_TO_CYCLONE_DOMAIN;
    let mut node = loopback_node(domain, "interop_publisher");

    let mut covariance = [0.0; 36];
    for (i, c) in covariance.iter_mut().enumerate() {
        *c = i as f64 * 0.125 - 1.0;
    }
    let cases = vec![
        case(
            &mut node,
            "/ultrasonic/left",
            sensor_qos(),
            Range {
                header: stamp(12, 345_000_000, "ultrasonic_left_link"),
                radiation_type: Range::ULTRASOUND,
                field_of_view: 0.2618,
                min_range: 0.02,
                max_range: 4.0,
                range: f32::INFINITY,
                variance: 0.0025,
            },
            true,
        ),
        case(
            &mut node,
            "/colour/left",
            sensor_qos(),
            ColourReading {
                header: stamp(12, 345_000_000, "colour_left_link"),
                colour: ColorRGBA {
                    r: 1.0,
                    g: 0.2,
                    b: 0.1,
                    a: 1.0,
                },
                intensity: 0.75,
                field_of_view: 1.047,
                min_range: 0.05,
                max_range: 2.5,
            },
            true,
        ),
        case(
            &mut node,
            "/odom",
            reliable_qos(),
            Odometry {
                header: stamp(7, 1, "odom"),
                child_frame_id: "base_link".into(),
                pose: PoseWithCovariance {
                    pose: Pose {
                        position: Point {
                            x: 1.5,
                            y: -0.25,
                            z: 0.0,
                        },
                        orientation: Quaternion::from_yaw(0.7),
                    },
                    covariance,
                },
                twist: TwistWithCovariance {
                    twist: Twist {
                        linear: Vector3 {
                            x: 0.12,
                            y: 0.0,
                            z: 0.0,
                        },
                        angular: Vector3 {
                            x: 0.0,
                            y: 0.0,
                            z: -0.3,
                        },
                    },
                    covariance: covariance.map(|c| -c),
                },
            },
            true,
        ),
        case(
            &mut node,
            "/clock",
            reliable_qos(),
            Clock {
                clock: Time {
                    sec: 42,
                    nanosec: 999_999_999,
                },
            },
            true,
        ),
        case(
            &mut node,
            "/episode",
            latched_qos(),
            EpisodeEvent {
                header: stamp(40, 500_000_000, "odom"),
                episode: 17,
                event: EpisodeEvent::COLLIDED,
                phase: "train".into(),
                duration: 12.345,
                path_length: 3.21,
                straight_line_distance: 2.5,
                distance_to_target: 0.875,
                scenario_seed: 0xDEAD_BEEF_0000_0001,
                start_x: -1.0,
                start_y: 0.5,
                start_theta: -std::f64::consts::FRAC_PI_2,
                target_x: 1.25,
                target_y: -0.75,
            },
            false,
        ),
        case(
            &mut node,
            "/reward",
            reliable_qos(),
            Reward {
                header: stamp(40, 490_000_000, "base_link"),
                reward: -1.0,
                cause: Reward::COLLISION,
            },
            true,
        ),
        case(
            &mut node,
            "/brain/group_weights",
            reliable_qos(),
            GroupWeights {
                header: stamp(41, 0, ""),
                pre_groups: ["tarL", "tarR", "obsL", "obsR"].map(String::from).to_vec(),
                post_groups: vec!["ML".into(), "MR".into()],
                mean_weight: vec![1.0, 2.5, 2.5, 1.0, 0.25, 3.75, 3.75, 0.0],
            },
            true,
        ),
        case(
            &mut node,
            "/brain/spike_counts",
            sensor_qos(),
            SpikeCounts {
                header: stamp(41, 10_000_000, ""),
                groups: ["tarL", "tarR", "obsL", "obsR", "ML", "MR"]
                    .map(String::from)
                    .to_vec(),
                counts: vec![0, 3, 25, 1, 120, u32::MAX],
                neurons: vec![25, 25, 25, 25, 100, 100],
                window: 0.01,
            },
            true,
        ),
        case(
            &mut node,
            "/velocity_controller/commands",
            reliable_qos(),
            Float64MultiArray {
                layout: MultiArrayLayout {
                    dim: vec![MultiArrayDimension {
                        label: "wheels".into(),
                        size: 2,
                        stride: 2,
                    }],
                    data_offset: 0,
                },
                data: vec![3.5, -1.0e-3],
            },
            true,
        ),
        case(
            &mut node,
            "/diff_drive_controller/cmd_vel",
            reliable_qos(),
            TwistStamped {
                header: stamp(41, 20_000_000, "base_link"),
                twist: Twist {
                    linear: Vector3 {
                        x: 0.08,
                        y: 0.0,
                        z: 0.0,
                    },
                    angular: Vector3 {
                        x: 0.0,
                        y: 0.0,
                        z: 1.25,
                    },
                },
            },
            true,
        ),
        case(
            &mut node,
            "/brain/dopamine",
            reliable_qos(),
            Float32 { data: 0.3 },
            true,
        ),
    ];
    let mut cases = cases;

    // `list -t`, waiting (bounded) for all our topics to be discovered.
    let mut list_args = vec!["list", "-t", "--timeout", "15"];
    for c in &cases {
        list_args.extend(["--wait-for", c.topic]);
    }
    let mut list = Running::spawn(
        "ros2_inspect.py list -t",
        inspect(domain, &list_args),
        TIMEOUT,
    );

    // One echo per topic; the type is given except for two topics, where
    // the tool takes it from the discovered publisher.
    for c in &mut cases {
        let mut args = vec!["echo", c.topic];
        if !matches!(c.topic, "/odom" | "/clock") {
            args.push(&c.ros_type);
        }
        args.extend(["--once", "--json", "--timeout", "15"]);
        c.echo = Some(Running::spawn(
            format!("ros2_inspect.py {}", args.join(" ")),
            inspect(domain, &args),
            TIMEOUT,
        ));
    }

    // Publish until every echo has printed (samples sent before a reader
    // matched are lost, so keep sending; each process has its own deadline).
    loop {
        for c in cases.iter().filter(|c| c.repeat) {
            (c.publish)();
        }
        let mut done = list.poll();
        for c in &mut cases {
            done &= c.echo.as_mut().unwrap().poll();
        }
        if done {
            break;
        }
        thread::sleep(Duration::from_millis(20));
    }

    let listing = list.stdout();
    let mut problems = Vec::new();
    for c in &mut cases {
        let line = format!("{} [{}]", c.topic, c.ros_type);
        if !listing.lines().any(|l| l == line) {
            problems.push(format!("list -t lacks '{line}'"));
        }
        let out = c.echo.as_mut().unwrap().stdout();
        let lines: Vec<&str> = out.lines().collect();
        if lines.len() != 1 {
            problems.push(format!(
                "{}: echo --once printed {} lines:\n{out}",
                c.topic,
                lines.len()
            ));
            continue;
        }
        let json: Json = serde_json::from_str(lines[0])
            .unwrap_or_else(|e| panic!("{}: bad JSON {e}: {}", c.topic, lines[0]));
        let mut diffs = Vec::new();
        compare(&c.expected, &json, "", &mut diffs);
        problems.extend(
            diffs
                .into_iter()
                .map(|d| format!("{} [{}] {d}", c.topic, c.ros_type)),
        );
    }
    assert!(
        problems.is_empty(),
        "Cyclone DDS decoded differently:\n  {}\nlist -t:\n{listing}",
        problems.join("\n  ")
    );
    eprintln!(
        "rust -> cyclone: {} topics in {:?}",
        cases.len(),
        started.elapsed()
    );
}

fn take_within<M: 'static + DeserializeOwned>(sub: &Subscription<M>, got: &mut Option<M>) {
    if got.is_none()
        && let Some((msg, _info)) = sub.take().expect("take")
    {
        *got = Some(msg);
    }
}

#[test]
fn cyclone_publishers_are_decoded_by_rust() {
    let started = Instant::now();
    let domain = CYCLONE_TO_RUST_DOMAIN;
    let mut node = loopback_node(domain, "interop_subscriber");
    let cmd_vel = subscription::<Twist>(&mut node, "/cmd_vel", reliable_qos());
    let reward = subscription::<Reward>(&mut node, "/reward", reliable_qos());
    let range = subscription::<Range>(&mut node, "/ultrasonic/right", sensor_qos());

    let mut pubs = vec![
        Running::spawn(
            "pub /cmd_vel",
            inspect(
                domain,
                &[
                    "pub",
                    "/cmd_vel",
                    "geometry_msgs/msg/Twist",
                    "{linear: {x: 0.1}}",
                    "--once",
                ],
            ),
            TIMEOUT,
        ),
        Running::spawn(
            "pub /reward",
            inspect(
                domain,
                &[
                    "pub",
                    "/reward",
                    "snn_nav_msgs/msg/Reward",
                    r#"{"header": {"stamp": {"sec": 5, "nanosec": 6}, "frame_id": "base_link"}, "reward": 0.5, "cause": 4}"#,
                    "--once",
                ],
            ),
            TIMEOUT,
        ),
        // Best effort: nothing is resent, so send several.
        Running::spawn(
            "pub /ultrasonic/right",
            inspect(
                domain,
                &[
                    "pub",
                    "/ultrasonic/right",
                    "sensor_msgs/msg/Range",
                    "{header: {frame_id: ultrasonic_right_link}, radiation_type: 0, field_of_view: 0.26, \
                     min_range: 0.02, max_range: 4.0, range: .inf, variance: 0.01}",
                    "--qos",
                    "best_effort",
                    "--times",
                    "40",
                    "--rate",
                    "40",
                    "--quiet",
                ],
            ),
            TIMEOUT,
        ),
    ];

    let (mut got_twist, mut got_reward, mut got_range) = (None, None, None);
    let deadline = Instant::now() + TIMEOUT;
    loop {
        take_within(&cmd_vel, &mut got_twist);
        take_within(&reward, &mut got_reward);
        take_within(&range, &mut got_range);
        let all = got_twist.is_some() && got_reward.is_some() && got_range.is_some();
        let mut exited = true;
        for p in &mut pubs {
            exited &= p.poll();
        }
        if all && exited {
            break;
        }
        if Instant::now() > deadline || (exited && !all) {
            let mut report = String::new();
            for p in &pubs {
                if let Some(out) = p.output() {
                    report += &format!(
                        "\n{} ({}):\n{}{}",
                        p.what(),
                        out.status,
                        String::from_utf8_lossy(&out.stdout),
                        String::from_utf8_lossy(&out.stderr)
                    );
                }
            }
            panic!(
                "not received from Cyclone DDS within {TIMEOUT:?}: cmd_vel {:?}, reward {:?}, range {:?}{report}",
                got_twist, got_reward, got_range
            );
        }
        thread::sleep(Duration::from_millis(5));
    }
    for p in &mut pubs {
        p.stdout();
    }

    assert_eq!(
        got_twist.unwrap(),
        Twist {
            linear: Vector3 {
                x: 0.1,
                y: 0.0,
                z: 0.0
            },
            angular: Vector3::default()
        }
    );
    assert_eq!(
        got_reward.unwrap(),
        Reward {
            header: stamp(5, 6, "base_link"),
            reward: 0.5,
            cause: Reward::SHAPING
        }
    );
    assert_eq!(
        got_range.unwrap(),
        Range {
            header: Header::new(Time::default(), "ultrasonic_right_link"),
            radiation_type: Range::ULTRASOUND,
            field_of_view: 0.26,
            min_range: 0.02,
            max_range: 4.0,
            range: f32::INFINITY,
            variance: 0.01,
        }
    );
    eprintln!("cyclone -> rust: 3 topics in {:?}", started.elapsed());
}
