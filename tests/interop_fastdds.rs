//! The project's nodes seen from eProsima Fast DDS, the DDS of ROS 2's
//! default RMW (rmw_fastrtps), through the test peer
//! `target/fastdds-peer/snn-nav-fastdds-peer` (C++, `tests/fastdds/`, built
//! by `scripts/setup-fastdds.sh` against Debian's Fast DDS 2.9, with
//! hand-written CDR for each type). The peer lists topics as
//! `ros2 topic list -t` does, decodes samples field by field, publishes
//! commands, and calls parameter services and reads `/rosout` the way an
//! rmw_fastrtps node does.
//!
//! This file: topics, types, samples and commands. The parameter
//! services and `/rosout` are in `interop_fastdds_services.rs`.
//!
//! Every participant is loopback only (the peer's transport is whitelisted
//! to 127.0.0.1, without multicast). DDS domains 150 and 153-155, one
//! per test (151 and 152 are msgs/tests/interop_cyclone.rs').

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::fastdds_peer::{f, finish, finish_failed, json_lines, peer};
use common::{BLUE, RED, context, corridor_scenario, write_scenarios};
use futures::StreamExt;
use snn_nav_config::SimulatorParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_ros::qos;
use snn_nav_session::{ScenarioSource, Session};
use snn_nav_simulator_node::{Control, SimulatorHandle, SimulatorNode};
use snn_nav_world::{Obstacle, Pose2, Scenario, ScenarioSet, Target};

/// A robot at (-1.5, 0) heading +x with a box ahead-left, in view of the
/// left sonar only: with `max_range` 3 m the left sonar reads the box and
/// the right one reads +inf (nothing within range).
fn box_left_scenario() -> Scenario {
    Scenario {
        seed: None,
        obstacles: vec![Obstacle::fixed([-0.5, 0.45], [0.15, 0.15], 0.0, BLUE)],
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
