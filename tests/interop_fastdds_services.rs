//! The project's parameter services and `/rosout` seen from eProsima Fast
//! DDS (rmw_fastrtps' DDS) through the test peer (see
//! `interop_fastdds.rs`): the peer calls the rcl_interfaces services with
//! rmw_fastrtps' request/reply mapping, against the real brain node (its
//! own services, `snn_nav_ros::params`) and against a scratch ros2-client
//! node with ros2-client's built-in ones, and reads `/rosout` from a
//! scratch node's `rosout!` and from a real node process (the project's
//! own writer). Loopback only; domains 73 and 156-159, one per
//! test.

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::context;
use common::fastdds_peer::{LIMIT, f, finish, finish_failed, json_lines, peer};
use futures::StreamExt;
use ros2_client::{NodeName, NodeOptions, ParameterValue, rosout};
use snn_nav_msgs::RosMessage;
use snn_nav_ros::qos;
use snn_nav_testkit::Running;

/// A scratch ros2-client node serving its parameters (ros2-client's own
/// parameter services, run by its spinner).
fn scratch_node(ctx: &ros2_client::Context, name: &str) -> ros2_client::Node {
    let options = NodeOptions::new()
        .start_parameter_services(true)
        .declare_parameter("gain", ParameterValue::Double(0.5))
        .declare_parameter("label", ParameterValue::String("left".into()))
        .declare_parameter("steps", ParameterValue::Integer(7));
    let mut node = ctx
        .new_node(NodeName::new("/", name).unwrap(), options)
        .unwrap();
    let spinner = node.spinner().unwrap();
    tokio::spawn(spinner.spin());
    node
}

/// The peer lists, gets and sets parameters of a ros2-client node over the
/// rcl_interfaces services, with rmw_fastrtps' request/reply mapping.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_lists_gets_and_sets_parameters_of_a_ros2_client_node() {
    const DOMAIN: u16 = 156;
    let ctx = context(DOMAIN);
    let node = scratch_node(&ctx, "scratch_params");
    let t = ["--timeout", "20"];
    let run = |what: &str, args: &[&str]| {
        let mut a = args.to_vec();
        a.extend(t);
        peer(DOMAIN, what, &a)
    };

    let names = finish(run("param-list", &["param-list", "/scratch_params"])).await;
    for n in ["gain", "label", "steps"] {
        assert!(names.lines().any(|l| l == n), "{n} not listed:\n{names}");
    }

    let got = finish(run(
        "param-get",
        &[
            "param-get",
            "/scratch_params",
            "gain",
            "label",
            "steps",
            "nosuch",
        ],
    ))
    .await;
    let got = json_lines("param-get", &got);
    assert_eq!(got.len(), 4, "{got:?}");
    assert_eq!(got[0]["name"], "gain");
    assert_eq!(got[0]["type"], "double");
    assert_eq!(got[0]["value"], 0.5);
    assert_eq!(got[1]["type"], "string");
    assert_eq!(got[1]["value"], "left");
    assert_eq!(got[2]["type"], "integer");
    assert_eq!(got[2]["value"], 7);
    assert_eq!(got[3]["type"], "not set", "{:?}", got[3]);

    // The node name without its leading slash works too.
    let set = finish(run(
        "param-set",
        &["param-set", "scratch_params", "gain=0.75", "label=right"],
    ))
    .await;
    for r in json_lines("param-set", &set) {
        assert_eq!(r["successful"], true, "{r}");
    }
    assert_eq!(
        node.get_parameter("gain"),
        Some(ParameterValue::Double(0.75))
    );
    assert_eq!(
        node.get_parameter("label"),
        Some(ParameterValue::String("right".into()))
    );
    let got = finish(run("param-get", &["param-get", "/scratch_params", "gain"])).await;
    assert_eq!(json_lines("param-get", &got)[0]["value"], 0.75);

    // Undeclared parameters are refused (exit status 4, with the reason).
    let (code, out, err) = finish_failed(run(
        "param-set undeclared",
        &["param-set", "/scratch_params", "undeclared=1"],
    ))
    .await;
    assert_eq!(code, Some(4), "stdout {out}\nstderr {err}");
    let r = &json_lines("param-set", &out)[0];
    assert_eq!(r["successful"], false, "{r}");
    assert_eq!(node.get_parameter("undeclared"), None);
}

/// No server: the peer's service client says so and names the fix.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_service_client_names_the_missing_server() {
    const DOMAIN: u16 = 158;
    let started = Instant::now();
    let (code, _, err) = finish_failed(peer(
        DOMAIN,
        "param-get",
        &["param-get", "/no_such_node", "gain", "--timeout", "2"],
    ))
    .await;
    assert_eq!(code, Some(3), "{err}");
    assert!(
        err.contains("no server of service /no_such_node/get_parameters matched"),
        "{err}"
    );
    assert!(err.contains("ROS_DOMAIN_ID=158"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(10));
}

/// `/rosout` (reliable, transient local): a record logged before the peer
/// joined reaches it from the writer's history, then live records do.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_receives_rosout_records_of_a_ros2_client_node() {
    const DOMAIN: u16 = 157;
    let ctx = context(DOMAIN);
    let node = ctx
        .new_node(
            NodeName::new("/", "scratch_logger").unwrap(),
            NodeOptions::new().enable_rosout(true),
        )
        .unwrap();
    rosout!(
        node,
        ros2_client::ros2::LogLevel::Warn,
        "logged before the peer joined"
    );

    let mut reader = peer(
        DOMAIN,
        "rosout",
        &[
            "rosout",
            "--count",
            "2",
            "--name",
            "scratch_logger",
            "--timeout",
            "30",
        ],
    );
    // Time for the peer to match and take the history before live records
    // replace it (the writer keeps the last one).
    tokio::time::sleep(Duration::from_secs(3)).await;
    let mut i = 0;
    let out = loop {
        rosout!(node, ros2_client::ros2::LogLevel::Info, "live record {i}");
        i += 1;
        tokio::time::sleep(Duration::from_millis(100)).await;
        if reader.poll() {
            break finish(reader).await;
        }
    };
    let recs = json_lines("rosout", &out);
    assert_eq!(recs.len(), 2, "{out}");
    for r in &recs {
        assert_eq!(r["name"], "scratch_logger");
        assert!(
            r["file"]
                .as_str()
                .unwrap()
                .ends_with("interop_fastdds_services.rs"),
            "{r}"
        );
        assert!(f(r, "line") > 0.0 && f(r, "stamp.sec") > 1.6e9, "{r}");
    }
    assert_eq!(recs[0]["msg"], "logged before the peer joined", "{out}");
    assert_eq!(recs[0]["level"], 30, "WARN");
    assert!(
        recs[1]["msg"].as_str().unwrap().starts_with("live record "),
        "{out}"
    );
    assert_eq!(recs[1]["level"], 20, "INFO");
}

/// The real brain node (lockstep, driven by frames from a Rust stand-in
/// robot) seen from the peer as `ros2 param` on rmw_fastrtps sees it: it
/// lists the declared names, gets the values the node runs with, and a
/// set of `decoding.base_speed` changes the commands the node publishes;
/// read-only and unknown parameters are refused with the reason; every
/// accepted change is announced on `/parameter_events`.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_lists_gets_and_sets_parameters_of_the_brain_node() {
    use ros2_client::parameters::raw;
    use snn_nav_brain_node::BrainNode;
    use snn_nav_config::BrainParams;
    use snn_nav_msgs::builtin_interfaces::Time;
    use snn_nav_msgs::geometry_msgs::Twist;
    use snn_nav_msgs::msg::{ColourReading, Reward};
    use snn_nav_msgs::sensor_msgs::Range;
    use snn_nav_msgs::std_msgs::{ColorRGBA, Header};

    const DOMAIN: u16 = 73;
    let ctx = context(DOMAIN);
    let tree = snn_nav_config::load::tree::<BrainParams>("/", "brain", &[], &[]).unwrap();
    let p = snn_nav_config::load::typed::<BrainParams>(&tree).unwrap();
    let (node, brain_handle) = BrainNode::new(&ctx, "/", "brain", vec![], p.clone()).unwrap();
    let brain_task = tokio::spawn(node.serve_parameters(tree).unwrap().run());

    // The stand-in robot: a complete frame (nothing in range, nothing
    // seen) every 20 ms of wall time, 10 ms apart in stamps.
    // A participant of its own: rustdds matches no reader with a writer of
    // the same participant.
    let robot_ctx = context(DOMAIN);
    let mut me = common::client_node(&robot_ctx, "/", "fake_robot");
    let s = qos::sensor_data();
    let us = ["ultrasonic/left", "ultrasonic/right"].map(|t| {
        me.publisher::<Range>(t, Range::type_name(), s.clone())
            .unwrap()
    });
    let colour = ["colour/left", "colour/right"].map(|t| {
        me.publisher::<ColourReading>(t, ColourReading::type_name(), s.clone())
            .unwrap()
    });
    let reward = me
        .publisher::<Reward>("reward", Reward::type_name(), qos::reliable())
        .unwrap();
    let cmd = me
        .subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    let events = me
        .subscription::<raw::ParameterEvent>(
            "/parameter_events",
            ros2_client::MessageTypeName::new("rcl_interfaces", "ParameterEvent"),
            snn_nav_ros::params::events_qos(),
        )
        .unwrap();
    let speeds = Arc::new(Mutex::new(Vec::<f64>::new()));
    let sp = speeds.clone();
    tokio::spawn(async move {
        let mut st = Box::pin(cmd.async_stream());
        while let Some(Ok((m, _))) = st.next().await {
            sp.lock().unwrap().push(m.linear.x);
        }
    });
    let seen = Arc::new(Mutex::new(Vec::<raw::ParameterEvent>::new()));
    let se = seen.clone();
    tokio::spawn(async move {
        let mut st = Box::pin(events.async_stream());
        while let Some(Ok((m, _))) = st.next().await {
            se.lock().unwrap().push(m);
        }
    });
    tokio::spawn(async move {
        let _me = me;
        for k in 1u64.. {
            let ns = k * 10_000_000;
            let header = |f: &str| Header {
                stamp: Time {
                    sec: (ns / 1_000_000_000) as i32,
                    nanosec: (ns % 1_000_000_000) as u32,
                },
                frame_id: f.into(),
            };
            for p in &us {
                let _ = p.publish(Range {
                    header: header("us"),
                    radiation_type: Range::ULTRASOUND,
                    field_of_view: 0.52,
                    min_range: 0.02,
                    max_range: 4.0,
                    range: f32::INFINITY,
                    variance: 0.0,
                });
            }
            for p in &colour {
                let _ = p.publish(ColourReading {
                    header: header("colour"),
                    colour: ColorRGBA::default(),
                    intensity: 0.0,
                    field_of_view: 3.0,
                    min_range: 0.0,
                    max_range: 6.0,
                });
            }
            let _ = reward.publish(Reward {
                header: header("base_link"),
                reward: 0.0,
                cause: Reward::NONE,
            });
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    });
    async fn speed_seen(speeds: &Arc<Mutex<Vec<f64>>>, v: f64) {
        common::wait_for(
            &format!("a cmd_vel with linear.x = {v}"),
            Duration::from_secs(60),
            || speeds.lock().unwrap().contains(&v).then_some(()),
        )
        .await
    }
    // The brain drives at its shipped base speed (nothing in range).
    speed_seen(&speeds, p.brain.decoding.base_speed).await;

    let t = ["--timeout", "20"];
    let run = |what: &str, args: &[&str]| {
        let mut a = args.to_vec();
        a.extend(t);
        peer(DOMAIN, what, &a)
    };
    let names = finish(run("param-list", &["param-list", "/brain"])).await;
    for n in [
        "use_sim_time",
        "phase",
        "decoding.turn_gain",
        "network.populations.motor.size",
    ] {
        assert!(names.lines().any(|l| l == n), "{n} not listed:\n{names}");
    }
    let got = finish(run(
        "param-get",
        &[
            "param-get",
            "/brain",
            "decoding.turn_gain",
            "phase",
            "seed",
            "use_sim_time",
        ],
    ))
    .await;
    let got = json_lines("param-get", &got);
    assert_eq!(got[0]["type"], "double");
    assert_eq!(f(&got[0], "value"), p.brain.decoding.turn_gain);
    assert_eq!(got[1]["value"], p.node.phase.to_string());
    assert_eq!(got[2]["value"], p.node.seed);
    assert_eq!(got[3]["value"], false);

    // Accepted: the node's commands follow the new base speed.
    let set = finish(run(
        "param-set",
        &[
            "param-set",
            "/brain",
            "decoding.base_speed=0.05",
            "phase=test",
        ],
    ))
    .await;
    for r in json_lines("param-set", &set) {
        assert_eq!(r["successful"], true, "{r}");
    }
    speed_seen(&speeds, 0.05).await;
    let got = finish(run("param-get", &["param-get", "/brain", "phase"])).await;
    assert_eq!(json_lines("param-get", &got)[0]["value"], "test");

    // Refused, with the reason (exit status 4): read-only, unknown, range.
    for (spec, why) in [
        ("seed=3", "read-only"),
        ("no_such=1", "not a parameter"),
        ("decoding.smoothing=2.0", "outside [0, 1]"),
    ] {
        let (code, out, err) = finish_failed(run(
            &format!("param-set {spec}"),
            &["param-set", "/brain", spec],
        ))
        .await;
        assert_eq!(code, Some(4), "stdout {out}\nstderr {err}");
        let r = &json_lines("param-set", &out)[0];
        assert_eq!(r["successful"], false, "{r}");
        assert!(r["reason"].as_str().unwrap().contains(why), "{r}");
    }
    let got = finish(run("param-get", &["param-get", "/brain", "seed"])).await;
    assert_eq!(json_lines("param-get", &got)[0]["value"], p.node.seed);

    let ev = common::wait_for("the two parameter events", Duration::from_secs(30), || {
        let e = seen.lock().unwrap();
        (e.len() >= 2).then(|| e.clone())
    })
    .await;
    let names: Vec<(&str, &str)> = ev
        .iter()
        .flat_map(|e| {
            e.changed_parameters
                .iter()
                .map(|c| (e.node.as_str(), c.name.as_str()))
        })
        .collect();
    assert_eq!(
        names,
        [("/brain", "decoding.base_speed"), ("/brain", "phase")]
    );
    brain_handle.shutdown();
    brain_task.await.unwrap().unwrap();
}

/// `/rosout` of a real node process (`snn-nav node brain`, the project's
/// own rcl-like writer, not ros2-client's): the peer, started after the
/// node, gets the record of its start from the writer's history, with the
/// node's logger name and rcl's INFO level.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_receives_rosout_records_of_the_brain_process() {
    const DOMAIN: u16 = 159;
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    cmd.args(["node", "brain", "--ros-args", "-p", "time_mode:=realtime"])
        .env("ROS_DOMAIN_ID", DOMAIN.to_string())
        .env_remove("RUST_LOG")
        .env_remove("SNN_NAV_DDS_INTERFACES")
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let mut brain = Running::spawn("snn-nav node brain", cmd, LIMIT);
    // The node's first records are written before the peer exists.
    tokio::time::sleep(Duration::from_secs(2)).await;
    assert!(
        !brain.poll(),
        "the brain exited early: {:?}",
        brain.output()
    );
    let reader = peer(
        DOMAIN,
        "rosout",
        &[
            "rosout",
            "--count",
            "1",
            "--name",
            "brain",
            "--timeout",
            "30",
        ],
    );
    let out = finish(reader).await;
    let recs = json_lines("rosout", &out);
    assert_eq!(recs.len(), 1, "{out}");
    assert_eq!(recs[0]["name"], "brain", "{out}");
    assert_eq!(recs[0]["level"], 20, "INFO: {out}");
    assert!(f(&recs[0], "stamp.sec") > 1.6e9, "{out}");
    assert!(
        recs[0]["msg"]
            .as_str()
            .unwrap()
            .starts_with("brain running"),
        "{out}"
    );
    drop(brain);
}
