//! The simulator node seen from a non-Rust DDS implementation, as
//! `ros2 topic list -t` / `echo` / `pub` would see it: Cyclone DDS (PyPI
//! `cyclonedds`) through `scripts/ros2_inspect.py`, which builds its types
//! from the `.msg` files. Needs `.venv/` (`scripts/setup-python.sh`).
//! Loopback only, DDS domain 21.

mod common;

use std::time::Duration;

use common::{context, corridor_scenario, write_scenarios};
use futures::StreamExt;
use snn_nav_config::SimulatorParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_ros::qos;
use snn_nav_session::{ScenarioSource, Session};
use snn_nav_simulator_node::{Control, SimulatorNode};
use snn_nav_testkit::{Running, first_json as json, inspect, json_f64 as f};
use snn_nav_world::ScenarioSet;

const DOMAIN: u16 = 21;
const LIMIT: Duration = Duration::from_secs(30);

fn echo_once(topic: &str) -> Running {
    Running::spawn(
        format!("echo {topic}"),
        inspect(
            DOMAIN,
            &["echo", topic, "--once", "--json", "--timeout", "20"],
        ),
        LIMIT,
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cyclone_lists_echoes_and_drives_the_simulator() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_scenarios(dir.path(), vec![corridor_scenario()]);
    let overrides = [
        "time_mode:=lockstep".to_owned(),
        format!("episodes.scenario_file:={file}"),
        "episodes.phase:=interop".into(),
    ];
    let p = snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], &overrides).unwrap();

    // What frame 0 must contain, from the same pure session.
    let (mut expected, _) = Session::new(
        p.world.clone(),
        p.reward.clone(),
        &p.session(),
        ScenarioSource::Replay(ScenarioSet {
            scenarios: vec![corridor_scenario()],
        }),
    )
    .unwrap();
    let frame0 = expected.frame().unwrap();

    let ctx = context(DOMAIN);
    let (sim, handle) = SimulatorNode::new(&ctx, "/", "simulator", vec![], p).unwrap();
    let sim_task = tokio::spawn(sim.run());

    // Lockstep without a commander: frame 0 is re-sent every 0.25 s, so
    // every echo gets it whenever it joins.
    let mut list = Running::spawn(
        "list -t",
        inspect(
            DOMAIN,
            &[
                "list",
                "-t",
                "--timeout",
                "20",
                "--wait-for",
                "/ultrasonic/left",
                "--wait-for",
                "/colour/right",
                "--wait-for",
                "/odom",
                "--wait-for",
                "/clock",
                "--wait-for",
                "/episode",
                "--wait-for",
                "/reward",
                "--wait-for",
                "/cmd_vel",
                "--wait-for",
                "/wheel_commands",
            ],
        ),
        LIMIT,
    );
    let mut us = echo_once("/ultrasonic/left");
    let mut colour = echo_once("/colour/right");
    let mut odom = echo_once("/odom");
    let mut clock = echo_once("/clock");
    let mut episode = echo_once("/episode");
    let mut reward = echo_once("/reward");

    let listing = tokio::task::spawn_blocking(move || list.stdout())
        .await
        .unwrap();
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
        assert!(
            listing.lines().any(|l| l.contains(topic) && l.contains(ty)),
            "{topic} [{ty}] not listed:\n{listing}"
        );
    }

    let (us, colour, odom, clock, episode, reward) = tokio::task::spawn_blocking(move || {
        (
            json(&mut us),
            json(&mut colour),
            json(&mut odom),
            json(&mut clock),
            json(&mut episode),
            json(&mut reward),
        )
    })
    .await
    .unwrap();

    let r = &frame0.readings;
    assert_eq!(us["radiation_type"], 0, "ULTRASOUND");
    assert_eq!(us["header"]["frame_id"], "ultrasonic_left");
    assert_eq!(f(&us, "range") as f32, r.ultrasonic[0].range);
    assert_eq!(f(&us, "max_range") as f32, r.ultrasonic[0].max_range);
    assert_eq!(
        f(&us, "field_of_view") as f32,
        r.ultrasonic[0].field_of_view
    );
    assert_eq!(colour["header"]["frame_id"], "colour_right");
    assert_eq!(f(&colour, "intensity") as f32, r.colour[1].intensity);
    assert_eq!(f(&colour, "colour.a") as f32, r.colour[1].colour.a);
    assert_eq!(odom["header"]["frame_id"], "odom");
    assert_eq!(odom["child_frame_id"], "base_link");
    assert_eq!(f(&odom, "pose.pose.position.x"), -1.5);
    assert_eq!(f(&odom, "pose.pose.orientation.w"), 1.0);
    assert_eq!(odom["pose"]["covariance"].as_array().unwrap().len(), 36);
    assert_eq!(
        (f(&clock, "clock.sec"), f(&clock, "clock.nanosec")),
        (0.0, 0.0)
    );
    assert_eq!(episode["event"], 0, "STARTED");
    assert_eq!(episode["phase"], "interop");
    assert_eq!(
        (f(&episode, "start_x"), f(&episode, "target_y")),
        (-1.5, 1.5)
    );
    assert_eq!(f(&reward, "reward"), 0.0);
    assert_eq!(reward["header"]["frame_id"], "base_link");

    // A Twist published from Python moves the robot.
    let sub_ctx = context(DOMAIN);
    let mut client = common::client_node(&sub_ctx, "/", "interop_client");
    let odom_sub = client
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let mut publisher = Running::spawn(
        "pub /cmd_vel",
        inspect(
            DOMAIN,
            &[
                "pub",
                "/cmd_vel",
                "geometry_msgs/msg/Twist",
                "{linear: {x: 0.1}}",
                "--rate",
                "100",
                "--times",
                "300",
            ],
        ),
        LIMIT,
    );
    let mut stream = Box::pin(odom_sub.async_stream());
    let moved = tokio::time::timeout(Duration::from_secs(20), async {
        while let Some(Ok((o, _))) = stream.next().await {
            if o.pose.pose.position.x > -1.5 {
                return o;
            }
        }
        panic!("odometry stream ended");
    })
    .await
    .expect("the robot moves under Python's commands");
    assert!((moved.twist.twist.linear.x - 0.1).abs() < 1e-12);
    publisher.kill();
    handle.send(Control::Shutdown);
    sim_task.await.unwrap().unwrap();
}
