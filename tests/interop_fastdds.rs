//! The project's nodes seen from eProsima Fast DDS, the DDS of ROS 2's
//! default RMW (rmw_fastrtps), through the test peer
//! `target/fastdds-peer/snn-nav-fastdds-peer` (C++, `tests/fastdds/`, built
//! by `scripts/setup-fastdds.sh` against Debian's Fast DDS 2.9, with
//! hand-written CDR for each type). The peer lists topics as
//! `ros2 topic list -t` does, decodes samples field by field, publishes
//! commands, and calls parameter services and reads `/rosout` the way an
//! rmw_fastrtps node does.
//!
//! The peer's parameter client is tested against the real brain node (its
//! own parameter services, `snn_nav_ros::params`) and against a scratch
//! ros2-client node with ros2-client's built-in ones; `/rosout` against a
//! scratch node's `rosout!`.
//!
//! Every participant is loopback only (the peer's transport is whitelisted
//! to 127.0.0.1, without multicast). DDS domains 150, 153-158 and 73, one
//! per test (151 and 152 are msgs/tests/interop_cyclone.rs').

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{BLUE, RED, context, corridor_scenario, write_scenarios};
use futures::StreamExt;
use ros2_client::{NodeName, NodeOptions, ParameterValue, rosout};
use serde_json::Value;
use snn_nav_config::SimulatorParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_ros::qos;
use snn_nav_session::{ScenarioSource, Session};
use snn_nav_simulator_node::{Control, SimulatorHandle, SimulatorNode};
use snn_nav_testkit::{Running, fastdds};
use snn_nav_world::{Obstacle, Pose2, Scenario, ScenarioSet, Target};

/// Deadline of every peer process (each also has its own `--timeout`).
const LIMIT: Duration = Duration::from_secs(60);

fn peer(domain: u16, what: &str, args: &[&str]) -> Running {
    Running::spawn(format!("fastdds-peer {what}"), fastdds(domain, args), LIMIT)
}

/// Its stdout (it must have succeeded), and its timing notes echoed to the
/// test's stderr (`cargo test -- --nocapture` shows discovery times).
async fn finish(mut r: Running) -> String {
    tokio::task::spawn_blocking(move || {
        let out = r.stdout();
        let err = String::from_utf8_lossy(&r.output().unwrap().stderr).into_owned();
        for l in err.lines().filter(|l| l.contains(" after ")) {
            eprintln!("[{}] {l}", r.what());
        }
        out
    })
    .await
    .unwrap()
}

/// Exit code and stderr of a run that is expected to fail.
async fn finish_failed(mut r: Running) -> (Option<i32>, String, String) {
    tokio::task::spawn_blocking(move || {
        let out = r.wait();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    })
    .await
    .unwrap()
}

fn json_lines(what: &str, out: &str) -> Vec<Value> {
    let v: Vec<Value> = out
        .lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{what}: bad JSON {l:?}: {e}")))
        .collect();
    assert!(!v.is_empty(), "{what}: no JSON line in {out:?}");
    v
}

/// The number at a dotted path; the peer writes non-finite floats as the
/// strings "inf", "-inf", "nan".
fn f(v: &Value, path: &str) -> f64 {
    let mut x = v;
    for p in path.split('.') {
        x = &x[p];
    }
    match x {
        Value::Number(n) => n.as_f64().unwrap(),
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        Value::String(s) if s == "nan" => f64::NAN,
        other => panic!("{path}: not a number: {other} in {v}"),
    }
}

/// A robot at (-1.5, 0) heading +x with a box ahead-left, in view of the
/// left sonar only: with `max_range` 3 m the left sonar reads the box and
/// the right one reads +inf (nothing within range).
fn box_left_scenario() -> Scenario {
    Scenario {
        seed: None,
        obstacles: vec![Obstacle {
            center: [-0.5, 0.45],
            half_extents: [0.15, 0.15],
            yaw: 0.0,
            colour: BLUE,
        }],
        target: Target {
            position: [-1.5, 1.5],
            radius: 0.1,
            colour: RED,
        },
        start: Pose2 {
            x: -1.5,
            y: 0.0,
            theta: 0.0,
        },
    }
}

fn start_simulator(
    domain: u16,
    p: SimulatorParams,
) -> (
    ros2_client::Context,
    SimulatorHandle,
    tokio::task::JoinHandle<
        Result<snn_nav_simulator_node::SimulatorSummary, snn_nav_simulator_node::SimulatorError>,
    >,
) {
    let ctx = context(domain);
    let (sim, handle) = SimulatorNode::new(&ctx, "/", "simulator", vec![], p).unwrap();
    (ctx, handle, tokio::spawn(sim.run()))
}

/// Realtime simulator parameters on the corridor scenario.
fn realtime_params(dir: &std::path::Path, extra: &[&str]) -> SimulatorParams {
    let file = write_scenarios(dir, vec![corridor_scenario()]);
    let mut overrides = vec![
        "time_mode:=realtime".to_owned(),
        format!("episodes.scenario_file:={file}"),
        "episodes.phase:=interop".into(),
    ];
    overrides.extend(extra.iter().map(|s| s.to_string()));
    snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], &overrides).unwrap()
}

/// The latest odometry, as a ros2-client subscriber on `domain` sees it.
fn watch_odometry(domain: u16) -> (ros2_client::Context, Arc<Mutex<Option<Odometry>>>) {
    let ctx = context(domain);
    let mut client = common::client_node(&ctx, "/", "interop_fastdds_client");
    let sub = client
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let latest = Arc::new(Mutex::new(None::<Odometry>));
    let l = latest.clone();
    tokio::spawn(async move {
        let _client = client;
        let mut s = Box::pin(sub.async_stream());
        while let Some(Ok((o, _))) = s.next().await {
            *l.lock().unwrap() = Some(o);
        }
    });
    (ctx, latest)
}

/// Waits until the robot has moved forward at the commanded 0.1 m/s.
async fn wait_for_motion(latest: &Arc<Mutex<Option<Odometry>>>, what: &str) -> Odometry {
    common::wait_for(what, Duration::from_secs(30), || {
        latest.lock().unwrap().clone().filter(|o| {
            o.pose.pose.position.x > -1.5 + 0.01 && (o.twist.twist.linear.x - 0.1).abs() < 1e-9
        })
    })
    .await
}

/// Peer first: the peer's `list` and `echo`s start before the simulator
/// exists; they discover it, list its topics with their ROS type names,
/// and decode Range (finite and +inf), ColourReading and Odometry field by
/// field, equal to what the same pure session computes for frame 0.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_lists_and_decodes_the_simulator_started_after_it() {
    const DOMAIN: u16 = 150;
    let dir = tempfile::tempdir().unwrap();
    let file = write_scenarios(dir.path(), vec![box_left_scenario()]);
    let overrides = [
        "time_mode:=lockstep".to_owned(),
        format!("episodes.scenario_file:={file}"),
        "episodes.phase:=interop".into(),
        "world.ultrasonic.max_range:=3.0".into(),
    ];
    let p = snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], &overrides).unwrap();
    let (mut expected, _) = Session::new(
        p.world.clone(),
        p.reward.clone(),
        &p.session(),
        ScenarioSource::Replay(ScenarioSet {
            scenarios: vec![box_left_scenario()],
        }),
    )
    .unwrap();
    let frame0 = expected.frame().unwrap();
    let us = &frame0.readings.ultrasonic;
    assert!(
        us[0].range.is_finite() && us[1].range == f32::INFINITY,
        "the scenario must give one finite and one +inf range: {us:?}"
    );

    let t = "--timeout";
    let mut list_args = vec!["list", t, "30"];
    let topics = [
        "/ultrasonic/left",
        "/ultrasonic/right",
        "/colour/left",
        "/colour/right",
        "/odom",
        "/clock",
        "/episode",
        "/reward",
        "/cmd_vel",
        "/wheel_commands",
    ];
    for topic in topics {
        list_args.extend(["--wait-for", topic]);
    }
    let list = peer(DOMAIN, "list", &list_args);
    let echo = |topic: &str, ty: Option<&str>| {
        let mut args = vec!["echo", topic];
        args.extend(ty);
        args.extend(["--count", "1", t, "30"]);
        peer(DOMAIN, &format!("echo {topic}"), &args)
    };
    let us_left = echo("/ultrasonic/left", Some("sensor_msgs/msg/Range"));
    // No type given: taken from the discovered publisher, as ros2 does.
    let us_right = echo("/ultrasonic/right", None);
    let colour_left = echo("/colour/left", Some("snn_nav_msgs/msg/ColourReading"));
    let colour_right = echo("/colour/right", Some("snn_nav_msgs/msg/ColourReading"));
    let odom = echo("/odom", Some("nav_msgs/msg/Odometry"));

    // The peers are up (or coming up) before the node.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let started = Instant::now();
    // Lockstep without a commander: frame 0 is re-sent every 0.25 s.
    let (_ctx, handle, sim_task) = start_simulator(DOMAIN, p.clone());

    let listing = finish(list).await;
    eprintln!("list done {:?} after the node started", started.elapsed());
    for (topic, ty) in [
        ("/ultrasonic/left", "sensor_msgs/msg/Range"),
        ("/ultrasonic/right", "sensor_msgs/msg/Range"),
        ("/colour/left", "snn_nav_msgs/msg/ColourReading"),
        ("/colour/right", "snn_nav_msgs/msg/ColourReading"),
        ("/odom", "nav_msgs/msg/Odometry"),
        ("/clock", "rosgraph_msgs/msg/Clock"),
        ("/episode", "snn_nav_msgs/msg/EpisodeEvent"),
        ("/reward", "snn_nav_msgs/msg/Reward"),
        ("/cmd_vel", "geometry_msgs/msg/Twist"),
        ("/wheel_commands", "std_msgs/msg/Float64MultiArray"),
    ] {
        let line = format!("{topic} [{ty}]");
        assert!(
            listing.lines().any(|l| l == line),
            "{line} not listed:\n{listing}"
        );
    }

    let w = &p.world;
    for (i, r, frame) in [
        (0, us_left, "ultrasonic_left"),
        (1, us_right, "ultrasonic_right"),
    ] {
        let v = &json_lines(frame, &finish(r).await)[0];
        assert_eq!(v["header"]["frame_id"], frame);
        assert_eq!(
            (f(v, "header.stamp.sec"), f(v, "header.stamp.nanosec")),
            (0.0, 0.0)
        );
        assert_eq!(v["radiation_type"], 0, "ULTRASOUND: {v}");
        assert_eq!(f(v, "range") as f32, us[i].range, "{frame}: {v}");
        assert_eq!(
            f(v, "field_of_view") as f32,
            w.ultrasonic.field_of_view as f32
        );
        assert_eq!(f(v, "min_range") as f32, w.ultrasonic.min_range as f32);
        assert_eq!(f(v, "max_range") as f32, 3.0);
        assert_eq!(f(v, "variance"), 0.0, "noise_std 0");
    }
    for (i, r, frame) in [
        (0, colour_left, "colour_left"),
        (1, colour_right, "colour_right"),
    ] {
        let v = &json_lines(frame, &finish(r).await)[0];
        let c = &frame0.readings.colour[i];
        assert_eq!(v["header"]["frame_id"], frame);
        assert_eq!(f(v, "intensity") as f32, c.intensity, "{frame}: {v}");
        for (k, want) in [
            ("r", c.colour.r),
            ("g", c.colour.g),
            ("b", c.colour.b),
            ("a", c.colour.a),
        ] {
            assert_eq!(
                f(v, &format!("colour.{k}")) as f32,
                want,
                "{frame}.{k}: {v}"
            );
        }
        assert_eq!(f(v, "field_of_view") as f32, w.colour.field_of_view as f32);
        assert_eq!(f(v, "min_range"), 0.0);
        assert_eq!(f(v, "max_range") as f32, w.colour.max_range as f32);
    }
    // The left camera sees the red target or the blue box: something.
    assert!(frame0.readings.colour[0].intensity > 0.0);

    let v = &json_lines("odom", &finish(odom).await)[0];
    assert_eq!(v["header"]["frame_id"], "odom");
    assert_eq!(v["child_frame_id"], "base_link");
    assert_eq!(
        (f(v, "header.stamp.sec"), f(v, "header.stamp.nanosec")),
        (0.0, 0.0)
    );
    for (path, want) in [
        ("pose.pose.position.x", -1.5),
        ("pose.pose.position.y", 0.0),
        ("pose.pose.position.z", 0.0),
        ("pose.pose.orientation.x", 0.0),
        ("pose.pose.orientation.y", 0.0),
        ("pose.pose.orientation.z", 0.0),
        ("pose.pose.orientation.w", 1.0),
        ("twist.twist.linear.x", 0.0),
        ("twist.twist.angular.z", 0.0),
    ] {
        assert_eq!(f(v, path), want, "{path}: {v}");
    }
    for cov in ["pose.covariance", "twist.covariance"] {
        let mut x = v;
        for p in cov.split('.') {
            x = &x[p];
        }
        let a = x.as_array().unwrap();
        assert_eq!(a.len(), 36, "{cov}");
        assert!(a.iter().all(|c| c.as_f64() == Some(0.0)), "{cov}: {x}");
    }

    handle.send(Control::Shutdown);
    sim_task.await.unwrap().unwrap();
}

/// Node first: the realtime simulator runs, then the peer joins, echoes
/// odometry and publishes `Twist` on `cmd_vel`; the robot moves.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_twist_drives_the_simulator_started_first() {
    const DOMAIN: u16 = 153;
    let dir = tempfile::tempdir().unwrap();
    let (_sim_ctx, handle, sim_task) = start_simulator(DOMAIN, realtime_params(dir.path(), &[]));
    let (_ctx, latest) = watch_odometry(DOMAIN);
    common::wait_for("the node's first odometry", Duration::from_secs(30), || {
        latest.lock().unwrap().clone()
    })
    .await;

    let echo = peer(
        DOMAIN,
        "echo /odom",
        &[
            "echo",
            "/odom",
            "nav_msgs/msg/Odometry",
            "--count",
            "3",
            "--timeout",
            "30",
        ],
    );
    let publisher = peer(
        DOMAIN,
        "pub /cmd_vel Twist",
        &[
            "pub",
            "/cmd_vel",
            "geometry_msgs/msg/Twist",
            "linear.x=0.1",
            "--rate",
            "50",
            "--count",
            "250",
            "--timeout",
            "30",
        ],
    );
    let moved = wait_for_motion(&latest, "the robot to move under Fast DDS's Twist").await;
    assert!(moved.twist.twist.angular.z.abs() < 1e-12);
    assert!(
        moved.header.stamp.sec > 0 || moved.header.stamp.nanosec > 0,
        "sim time runs"
    );

    let odoms = json_lines("echo /odom", &finish(echo).await);
    assert_eq!(odoms.len(), 3);
    for o in &odoms {
        assert_eq!(o["header"]["frame_id"], "odom");
        assert!(f(o, "pose.pose.position.x") >= -1.5, "{o}");
    }
    drop(publisher); // killed
    handle.send(Control::Shutdown);
    sim_task.await.unwrap().unwrap();
}

/// Peer first: the peer's `Twist` publisher starts before the simulator,
/// waits for the match, and then drives the robot.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_twist_drives_the_simulator_started_after_it() {
    const DOMAIN: u16 = 154;
    let publisher = peer(
        DOMAIN,
        "pub /cmd_vel Twist",
        &[
            "pub",
            "/cmd_vel",
            "geometry_msgs/msg/Twist",
            "linear.x=0.1",
            "--rate",
            "50",
            "--count",
            "300",
            "--timeout",
            "40",
        ],
    );
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (_ctx, latest) = watch_odometry(DOMAIN);
    let dir = tempfile::tempdir().unwrap();
    let (_sim_ctx, handle, sim_task) = start_simulator(DOMAIN, realtime_params(dir.path(), &[]));
    wait_for_motion(&latest, "the robot to move under Fast DDS's Twist").await;
    drop(publisher);
    handle.send(Control::Shutdown);
    sim_task.await.unwrap().unwrap();
}

/// `cmd_vel_type: twist_stamped`: the peer lists `/cmd_vel` as
/// `TwistStamped`, its `TwistStamped` moves the robot, and its `Twist`
/// finds no subscription (the type names differ, so DDS does not match).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fastdds_twist_stamped_drives_a_twist_stamped_simulator() {
    const DOMAIN: u16 = 155;
    let dir = tempfile::tempdir().unwrap();
    let p = realtime_params(dir.path(), &["cmd_vel_type:=twist_stamped"]);
    let (_sim_ctx, handle, sim_task) = start_simulator(DOMAIN, p);
    let (_ctx, latest) = watch_odometry(DOMAIN);

    // Listed before the peer's own writers exist, so only the node's
    // subscription types /cmd_vel.
    let listing = finish(peer(
        DOMAIN,
        "list",
        &["list", "--wait-for", "/cmd_vel", "--timeout", "30"],
    ))
    .await;
    assert!(
        listing
            .lines()
            .any(|l| l == "/cmd_vel [geometry_msgs/msg/TwistStamped]"),
        "{listing}"
    );
    let wrong = peer(
        DOMAIN,
        "pub /cmd_vel Twist",
        &[
            "pub",
            "/cmd_vel",
            "geometry_msgs/msg/Twist",
            "linear.x=0.2",
            "--timeout",
            "4",
        ],
    );
    let publisher = peer(
        DOMAIN,
        "pub /cmd_vel TwistStamped",
        &[
            "pub",
            "/cmd_vel",
            "geometry_msgs/msg/TwistStamped",
            "header.frame_id=base_link,twist.linear.x=0.1",
            "--rate",
            "50",
            "--count",
            "300",
            "--timeout",
            "40",
        ],
    );
    wait_for_motion(&latest, "the robot to move under Fast DDS's TwistStamped").await;
    let (code, _, err) = finish_failed(wrong).await;
    assert_eq!(code, Some(1), "a Twist writer must not match: {err}");
    assert!(
        err.contains("no subscription of rt/cmd_vel matched"),
        "{err}"
    );
    drop(publisher);
    handle.send(Control::Shutdown);
    sim_task.await.unwrap().unwrap();
}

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
            r["file"].as_str().unwrap().ends_with("interop_fastdds.rs"),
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
