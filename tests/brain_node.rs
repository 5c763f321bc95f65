//! The brain node over real DDS, fed by a Rust test client acting as the
//! robot: silent sensors, invalid readings, phase switching, state files,
//! sensors slower than the control period (realtime).

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{client_node, context};
use futures::StreamExt;
use snn_nav_brain_node::BrainNode;
use snn_nav_config::BrainParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::geometry_msgs::Twist;
use snn_nav_msgs::msg::{ColourReading, Reward};
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{ColorRGBA, Float32, Header, String as RosString};
use snn_nav_ros::qos;

fn params(overrides: &[&str]) -> BrainParams {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    snn_nav_config::load::<BrainParams>("/", "brain", &[], &o).expect("brain parameters")
}

fn header(ns: u64, frame: &str) -> Header {
    Header {
        stamp: Time {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        },
        frame_id: frame.into(),
    }
}

/// A test client standing in for the simulator: publishes frames.
struct FakeRobot {
    us: [snn_nav_ros::Pub<Range>; 2],
    colour: [snn_nav_ros::Pub<ColourReading>; 2],
    reward: snn_nav_ros::Pub<Reward>,
    _node: snn_nav_ros::RosNode,
}

impl FakeRobot {
    fn new(ctx: &ros2_client::Context) -> Self {
        let mut n = client_node(ctx, "/", "fake_robot");
        let s = qos::sensor_data();
        Self {
            us: [
                n.publisher("ultrasonic/left", Range::type_name(), s.clone())
                    .unwrap(),
                n.publisher("ultrasonic/right", Range::type_name(), s.clone())
                    .unwrap(),
            ],
            colour: [
                n.publisher("colour/left", ColourReading::type_name(), s.clone())
                    .unwrap(),
                n.publisher("colour/right", ColourReading::type_name(), s)
                    .unwrap(),
            ],
            reward: n
                .publisher("reward", Reward::type_name(), qos::reliable())
                .unwrap(),
            _node: n,
        }
    }

    /// One frame; `skip` leaves one sensor out ("colour/left"), `range`
    /// sets the left ultrasonic value.
    fn frame(&self, ns: u64, range_left: f32, skip_colour_left: bool) {
        let range = |v: f32, f: &str| Range {
            header: header(ns, f),
            radiation_type: Range::ULTRASOUND,
            field_of_view: 0.52,
            min_range: 0.02,
            max_range: 4.0,
            range: v,
            variance: 0.0,
        };
        self.us[0]
            .publish(range(range_left, "ultrasonic_left"))
            .unwrap();
        self.us[1]
            .publish(range(f32::INFINITY, "ultrasonic_right"))
            .unwrap();
        let colour = |f: &str| ColourReading {
            header: header(ns, f),
            colour: ColorRGBA {
                r: 0.9,
                g: 0.1,
                b: 0.1,
                a: 1.0,
            },
            intensity: 0.4,
            field_of_view: 3.0,
            min_range: 0.0,
            max_range: 6.0,
        };
        if !skip_colour_left {
            self.colour[0].publish(colour("colour_left")).unwrap();
        }
        self.colour[1].publish(colour("colour_right")).unwrap();
        self.reward
            .publish(Reward {
                header: header(ns, "base_link"),
                reward: 0.0,
                cause: Reward::NONE,
            })
            .unwrap();
    }
}

fn collect<T: serde::de::DeserializeOwned + Send + Sync + 'static>(
    sub: ros2_client::Subscription<T>,
) -> Arc<Mutex<Vec<(Instant, T)>>> {
    let got = Arc::new(Mutex::new(Vec::new()));
    let g = got.clone();
    tokio::spawn(async move {
        let mut s = Box::pin(sub.async_stream());
        while let Some(Ok((m, _))) = s.next().await {
            g.lock().unwrap().push((Instant::now(), m));
        }
    });
    got
}

/// Lockstep: frames flow, the brain drives; one sensor goes silent: the
/// brain holds its last reading for `encoding.hold_periods` periods (a lost
/// message), then stops the robot (zero twist) and runs no period (no
/// dopamine from stale data) until the sensor returns, then drives again.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn silent_sensor_stops_the_robot_and_pauses_the_network() {
    let ctx = context(41);
    let hold = 3;
    let p = params(&[
        "sensor_timeout:=0.3",
        "lockstep_grace:=0.05",
        &format!("encoding.hold_periods:={hold}"),
    ]);
    let (brain, handle) = BrainNode::new(&ctx, "/", "brain", vec![], p).unwrap();
    let task = tokio::spawn(brain.run());
    let robot_ctx = context(41);
    let robot = FakeRobot::new(&robot_ctx);
    let mut n = client_node(&robot_ctx, "/", "watcher");
    let cmds = collect(
        n.subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
            .unwrap(),
    );

    let mut t = 0u64;
    let mut send = async |frames: u32, skip: bool| {
        for _ in 0..frames {
            t += 10_000_000;
            robot.frame(t, f32::INFINITY, skip);
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
    };
    // Until the brain answers (discovery), then a while.
    let deadline = Instant::now() + Duration::from_secs(10);
    while cmds.lock().unwrap().is_empty() {
        assert!(Instant::now() < deadline, "the brain never answered");
        send(1, false).await;
    }
    send(100, false).await;
    let moving = cmds.lock().unwrap().last().unwrap().1.linear.x;
    assert!(moving > 0.1, "driving forward with nothing near: {moving}");

    // colour/left goes silent for 1 s.
    let silent_from = Instant::now();
    send(200, true).await;
    tokio::time::sleep(Duration::from_millis(400)).await;
    {
        let c = cmds.lock().unwrap();
        let after: Vec<f64> = c
            .iter()
            .filter(|(at, _)| *at > silent_from)
            .map(|(_, m)| m.linear.x)
            .collect();
        // The held periods (and an answer or two to frames sent before
        // the silence) may still drive; every later command is a stop.
        let tail = after.get(hold + 2..).unwrap_or(&[]);
        assert!(!tail.is_empty(), "the brain must command a stop: {after:?}");
        assert!(
            tail.iter().all(|v| *v == 0.0),
            "stopped while silent: {after:?}"
        );
    }
    // The sensor returns: driving again.
    let back = Instant::now();
    send(100, false).await;
    tokio::time::sleep(Duration::from_millis(200)).await;
    let resumed = cmds
        .lock()
        .unwrap()
        .iter()
        .filter(|(at, _)| *at > back)
        .any(|(_, m)| m.linear.x > 0.1);
    assert!(resumed, "the brain drives again when the sensor returns");
    handle.shutdown();
    let summary = task.await.unwrap().unwrap();
    assert!(summary.paused > 0, "{summary:?}");
    assert!(summary.held >= hold as u64, "{summary:?}");
    assert!(summary.ticks >= 200, "{summary:?}");
}

/// NaN and negative ranges and out-of-range intensities are dropped with a
/// warning; the node keeps running; such frames never reach the network.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn invalid_readings_are_dropped() {
    let ctx = context(42);
    let (brain, handle) = BrainNode::new(&ctx, "/", "brain", vec![], params(&[])).unwrap();
    let task = tokio::spawn(brain.run());
    let robot_ctx = context(42);
    let robot = FakeRobot::new(&robot_ctx);
    let mut n = client_node(&robot_ctx, "/", "watcher");
    let cmds = collect(
        n.subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
            .unwrap(),
    );
    let mut t = 0u64;
    let deadline = Instant::now() + Duration::from_secs(10);
    while cmds.lock().unwrap().is_empty() {
        assert!(Instant::now() < deadline, "the brain never answered");
        t += 10_000_000;
        robot.frame(t, 1.0, false);
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    for bad in [f32::NAN, -0.5, f32::NAN] {
        t += 10_000_000;
        robot.frame(t, bad, false);
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    robot.colour[0]
        .publish(ColourReading {
            header: header(t, "colour_left"),
            intensity: 7.0,
            ..Default::default()
        })
        .unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    handle.shutdown();
    let summary = task.await.unwrap().unwrap();
    assert!(summary.dropped >= 4, "{summary:?}");
}

/// Phase switching at run time over `~/phase`; dopamine is published.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn phase_topic_switches_and_bad_phases_are_refused() {
    let ctx = context(43);
    let (brain, handle) = BrainNode::new(&ctx, "/", "brain", vec![], params(&[])).unwrap();
    let task = tokio::spawn(brain.run());
    let c2 = context(43);
    let mut n = client_node(&c2, "/", "operator");
    let phase = n
        .publisher::<RosString>("brain/phase", RosString::type_name(), qos::reliable())
        .unwrap();
    let robot = FakeRobot::new(&c2);
    let dopamine = collect(
        n.subscription::<Float32>("brain/dopamine", Float32::type_name(), qos::reliable())
            .unwrap(),
    );
    let mut t = 0u64;
    let deadline = Instant::now() + Duration::from_secs(10);
    while dopamine.lock().unwrap().is_empty() {
        assert!(Instant::now() < deadline, "no dopamine published");
        t += 10_000_000;
        robot.frame(t, 1.0, false);
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    for text in ["test", "sideways"] {
        phase.publish(RosString { data: text.into() }).unwrap();
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    handle.shutdown();
    let summary = task.await.unwrap().unwrap();
    assert_eq!(summary.dropped, 1, "\"sideways\" is refused: {summary:?}");
}

/// The state file: saved atomically on shutdown, reloaded with the same
/// weights; a state of another network shape is refused with a message
/// naming the file.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn state_files_round_trip_and_other_shapes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("brain.state");
    let spec = format!("state_file:={}", file.display());
    let ctx = context(44);
    let (brain, handle) = BrainNode::new(&ctx, "/", "brain", vec![], params(&[&spec])).unwrap();
    let task = tokio::spawn(brain.run());
    let before = handle.snapshot().await.unwrap();
    handle.shutdown();
    task.await.unwrap().unwrap();
    assert!(file.exists());
    let (reloaded, handle) = BrainNode::new(&ctx, "/", "brain2", vec![], params(&[&spec])).unwrap();
    let task = tokio::spawn(reloaded.run());
    let after = handle.snapshot().await.unwrap();
    let proj = before.projection("sensory_to_motor").unwrap();
    assert_eq!(before.weights(proj).unwrap(), after.weights(proj).unwrap());
    handle.shutdown();
    task.await.unwrap().unwrap();

    // Another shape: 50 motor neurons per group.
    let other = params(&[
        &spec,
        "network.populations.motor.size:=100",
        "network.populations.motor.group_sizes:=[50, 50]",
    ]);
    let err = BrainNode::new(&ctx, "/", "brain3", vec![], other)
        .err()
        .expect("a state of another shape must be refused")
        .to_string();
    assert!(
        err.contains("brain.state") && err.contains("motor"),
        "{err}"
    );
    // A corrupt file: also a clear error, nothing silently replaced.
    std::fs::write(&file, b"not a state").unwrap();
    let err = BrainNode::new(&ctx, "/", "brain4", vec![], params(&[&spec]))
        .err()
        .expect("a corrupt state must be refused")
        .to_string();
    assert!(err.contains("brain.state"), "{err}");
}

/// Realtime, as on a robot whose driver publishes slower than the brain's
/// 10 ms period (10 and 20 Hz are common): the brain runs every period on
/// the latest readings, so it commands ~100 times a second and drives
/// between the readings instead of stopping for want of a fresh one.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn slow_sensors_are_held_between_readings_in_realtime() {
    for (domain, hz) in [(189u16, 10u64), (190, 20)] {
        let ctx = context(domain);
        let p = params(&["time_mode:=realtime", "require_reward:=false"]);
        let (brain, handle) = BrainNode::new(&ctx, "/", "brain", vec![], p).unwrap();
        let task = tokio::spawn(brain.run());
        let robot_ctx = context(domain);
        let robot = FakeRobot::new(&robot_ctx);
        let mut n = client_node(&robot_ctx, "/", "watcher");
        let cmds = collect(
            n.subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
                .unwrap(),
        );
        let gap = Duration::from_millis(1000 / hz);
        let mut t = 0u64;
        let mut send = async |frames: u64| {
            for _ in 0..frames {
                t += 1_000_000_000 / hz;
                robot.frame(t, f32::INFINITY, false);
                tokio::time::sleep(gap).await;
            }
        };
        // Until the brain drives (discovery and its first complete frame).
        let deadline = Instant::now() + Duration::from_secs(10);
        while !cmds.lock().unwrap().iter().any(|(_, m)| m.linear.x > 0.1) {
            assert!(Instant::now() < deadline, "{hz} Hz: the brain never drove");
            send(1).await;
        }
        let from = Instant::now();
        let frames = 2 * hz;
        send(frames).await;
        let during: Vec<f64> = cmds
            .lock()
            .unwrap()
            .iter()
            .filter(|(at, _)| *at > from)
            .map(|(_, m)| m.linear.x)
            .collect();
        handle.shutdown();
        let summary = task.await.unwrap().unwrap();
        // About 200 periods in those 2 s; well over one command per frame
        // even on a loaded machine.
        assert!(
            during.len() as u64 >= 3 * frames,
            "{hz} Hz: {} commands for {frames} frames",
            during.len()
        );
        assert!(
            during.iter().all(|v| *v > 0.1),
            "{hz} Hz: never stopped between readings: {during:?}"
        );
        assert!(summary.ticks >= 3 * frames, "{hz} Hz: {summary:?}");
    }
}
