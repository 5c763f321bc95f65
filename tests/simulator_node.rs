//! The simulator node over real DDS, with a Rust test client in the same
//! process: forward motion, collision, watchdog, bad commands.

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{client_node, context, corridor_scenario, wait_for, write_scenarios};
use futures::StreamExt;
use snn_nav_config::SimulatorParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::{Twist, Vector3};
use snn_nav_msgs::msg::EpisodeEvent;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::Float64MultiArray;
use snn_nav_ros::qos;
use snn_nav_simulator_node::{Control, SimulatorNode};

fn twist(linear: f64, angular: f64) -> Twist {
    Twist {
        linear: Vector3 {
            x: linear,
            y: 0.0,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: angular,
        },
    }
}

fn stamp_ns(o: &Odometry) -> u64 {
    o.header.stamp.sec as u64 * 1_000_000_000 + u64::from(o.header.stamp.nanosec)
}

fn params(overrides: &[String]) -> SimulatorParams {
    snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], overrides)
        .expect("simulator parameters")
}

/// Lockstep: drive forward at 0.2 m/s, answering each frame. After one
/// simulated second the robot has moved 0.2 m; it then runs into the box and
/// the collision event arrives with the distance travelled.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn lockstep_forward_motion_then_collision() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_scenarios(dir.path(), vec![corridor_scenario()]);
    let p = params(&[
        "time_mode:=lockstep".into(),
        format!("episodes.scenario_file:={file}"),
        "episodes.phase:=test".into(),
    ]);
    let sim_ctx = context(11);
    let (sim, handle) = SimulatorNode::new(&sim_ctx, "/", "simulator", vec![], p).unwrap();
    let sim_task = tokio::spawn(sim.run());

    let client_ctx = context(11);
    let mut client = client_node(&client_ctx, "/", "test_client");
    let odom = client
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let events = client
        .subscription::<EpisodeEvent>("episode", EpisodeEvent::type_name(), qos::events())
        .unwrap();
    let cmd = client
        .publisher::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();

    let got_events = Arc::new(Mutex::new(Vec::new()));
    let ev = got_events.clone();
    tokio::spawn(async move {
        let mut s = Box::pin(events.async_stream());
        while let Some(Ok((e, _))) = s.next().await {
            ev.lock().unwrap().push(e);
        }
    });

    // Answer every new frame with a forward command; remember the pose at
    // each simulated time.
    let mut last_stamp = None;
    let mut at_1s = None;
    let mut start_x = None;
    let mut odom_stream = Box::pin(odom.async_stream());
    let collision = || {
        got_events
            .lock()
            .unwrap()
            .iter()
            .find(|e| e.event == EpisodeEvent::COLLIDED)
            .cloned()
    };
    let mut last_odom = Instant::now();
    let collided = loop {
        // After the collision the simulator has no further scenario and
        // publishes no more frames, and the (reliable) event may arrive
        // after the last (best-effort) odometry: check it when odometry
        // pauses too.
        let step = Duration::from_millis(500);
        let Ok(next) = tokio::time::timeout(step, odom_stream.next()).await else {
            if let Some(e) = collision() {
                break e;
            }
            assert!(
                last_odom.elapsed() < Duration::from_secs(20),
                "odometry stopped coming"
            );
            continue;
        };
        last_odom = Instant::now();
        let (o, _) = next.unwrap().unwrap();
        let t = stamp_ns(&o);
        if last_stamp.is_some_and(|l| t <= l) {
            cmd.publish(twist(0.2, 0.0)).unwrap(); // a re-sent frame
            continue;
        }
        last_stamp = Some(t);
        start_x.get_or_insert(o.pose.pose.position.x);
        if t == 1_000_000_000 {
            at_1s = Some(o.pose.pose.position.x);
        }
        if let Some(e) = collision() {
            break e;
        }
        cmd.publish(twist(0.2, 0.0)).unwrap();
        assert!(t < 30_000_000_000, "no collision within 30 simulated s");
    };
    let start_x = start_x.unwrap();
    assert_eq!(start_x, -1.5);
    let moved = at_1s.expect("a frame at t = 1 s") - start_x;
    assert!(
        (moved - 0.2).abs() < 1e-9,
        "moved {moved} m in 1 s at 0.2 m/s"
    );
    // Box face at x = 0.3, footprint radius 0.105: contact at x = 0.195.
    let expected = 0.195 - start_x;
    assert!(
        (collided.path_length - expected).abs() <= 0.2 * 0.001 + 1e-9,
        "collided after {} m, expected {expected} m",
        collided.path_length
    );
    assert_eq!(collided.phase, "test");
    let started = got_events.lock().unwrap()[0].clone();
    assert_eq!(started.event, EpisodeEvent::STARTED);
    assert_eq!((started.start_x, started.target_y), (-1.5, 1.5));

    handle.send(Control::Shutdown);
    let summary = sim_task.await.unwrap().unwrap();
    assert!(summary.episodes >= 1);
}

/// Realtime: commands for 0.3 s, then silence; the watchdog (0.5 s) stops
/// the robot, and it stays stopped.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn realtime_watchdog_stops_the_robot() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_scenarios(dir.path(), vec![corridor_scenario()]);
    let p = params(&[
        "time_mode:=realtime".into(),
        format!("episodes.scenario_file:={file}"),
        "watchdog_timeout:=0.5".into(),
    ]);
    let sim_ctx = context(12);
    let (sim, handle) = SimulatorNode::new(&sim_ctx, "/", "simulator", vec![], p).unwrap();
    let sim_task = tokio::spawn(sim.run());

    let client_ctx = context(12);
    let mut client = client_node(&client_ctx, "/", "test_client");
    let odom = client
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let cmd = client
        .publisher::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    let latest = Arc::new(Mutex::new(None::<Odometry>));
    let l = latest.clone();
    tokio::spawn(async move {
        let mut s = Box::pin(odom.async_stream());
        while let Some(Ok((o, _))) = s.next().await {
            *l.lock().unwrap() = Some(o);
        }
    });

    // Command until the robot is seen moving (discovery takes a while).
    let deadline = std::time::Instant::now() + Duration::from_secs(10);
    loop {
        cmd.publish(twist(0.1, 0.0)).unwrap();
        tokio::time::sleep(Duration::from_millis(10)).await;
        let moving = latest
            .lock()
            .unwrap()
            .as_ref()
            .is_some_and(|o| o.twist.twist.linear.x > 0.09);
        if moving {
            break;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "the robot never moved"
        );
    }
    for _ in 0..30 {
        cmd.publish(twist(0.1, 0.0)).unwrap();
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    // Silence: within the watchdog timeout (plus a period) the robot stops.
    let stopped_at = std::time::Instant::now();
    let x_stopped = wait_for(
        "the watchdog to stop the robot",
        Duration::from_secs(3),
        || {
            latest
                .lock()
                .unwrap()
                .as_ref()
                .filter(|o| o.twist.twist.linear.x == 0.0)
                .map(|o| o.pose.pose.position.x)
        },
    )
    .await;
    let waited = stopped_at.elapsed();
    assert!(
        waited >= Duration::from_millis(300),
        "stopped after {waited:?}: before the watchdog timeout"
    );
    tokio::time::sleep(Duration::from_millis(300)).await;
    let x_later = latest
        .lock()
        .unwrap()
        .as_ref()
        .unwrap()
        .pose
        .pose
        .position
        .x;
    assert_eq!(x_later, x_stopped, "the robot stays stopped");
    handle.send(Control::Shutdown);
    sim_task.await.unwrap().unwrap();
}

/// Bad commands from the network: NaN twists and wrong-length wheel arrays
/// are refused (robot stopped), the node keeps running and still obeys good
/// commands; per-wheel commands work.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_commands_are_refused_and_the_node_keeps_running() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_scenarios(dir.path(), vec![corridor_scenario()]);
    let p = params(&[
        "time_mode:=lockstep".into(),
        format!("episodes.scenario_file:={file}"),
    ]);
    let sim_ctx = context(13);
    let (sim, handle) = SimulatorNode::new(&sim_ctx, "/", "simulator", vec![], p).unwrap();
    let sim_task = tokio::spawn(sim.run());
    let client_ctx = context(13);
    let mut client = client_node(&client_ctx, "/", "test_client");
    let odom = client
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let range = client
        .subscription::<Range>("ultrasonic/left", Range::type_name(), qos::sensor_data())
        .unwrap();
    let cmd = client
        .publisher::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    let wheels = client
        .publisher::<Float64MultiArray>(
            "wheel_commands",
            Float64MultiArray::type_name(),
            qos::reliable(),
        )
        .unwrap();

    let mut odom_stream = Box::pin(odom.async_stream());
    // Publishes `send()` until a frame newer than `after` arrives (a
    // command sent before discovery matched is lost, and the simulator
    // then re-sends the old frame).
    let mut step = async |after: u64, send: &dyn Fn()| loop {
        send();
        let (o, _) = tokio::time::timeout(Duration::from_secs(10), odom_stream.next())
            .await
            .expect("frames keep coming")
            .unwrap()
            .unwrap();
        if stamp_ns(&o) > after || after == u64::MAX {
            return o;
        }
    };
    let f0 = step(u64::MAX, &|| {}).await;
    // The ultrasonic sees the box ahead-left at a finite range.
    let r = wait_for("a range reading", Duration::from_secs(5), || {
        range.take().ok().flatten().map(|(r, _)| r)
    })
    .await;
    assert_eq!(r.radiation_type, Range::ULTRASOUND);
    assert!(
        r.range.is_finite() && r.range > 1.0 && r.range < 4.0,
        "{}",
        r.range
    );
    assert_eq!(r.header.frame_id, "ultrasonic_left");

    // NaN: refused, the robot does not move.
    let f1 = step(stamp_ns(&f0), &|| {
        cmd.publish(twist(f64::NAN, 0.0)).unwrap()
    })
    .await;
    assert_eq!(f1.pose.pose.position.x, f0.pose.pose.position.x);
    // Three wheel speeds: refused.
    let bad = || {
        wheels
            .publish(Float64MultiArray {
                data: vec![1.0, 1.0, 1.0],
                ..Default::default()
            })
            .unwrap()
    };
    let f2 = step(stamp_ns(&f1), &bad).await;
    assert_eq!(f2.pose.pose.position.x, f0.pose.pose.position.x);
    // Good per-wheel command: both wheels at 3 rad/s = 0.099 m/s.
    let good = || {
        wheels
            .publish(Float64MultiArray {
                data: vec![3.0, 3.0],
                ..Default::default()
            })
            .unwrap()
    };
    let f3 = step(stamp_ns(&f2), &good).await;
    let v = f3.twist.twist.linear.x;
    assert!((v - 3.0 * 0.033).abs() < 1e-12, "{v}");
    assert!(f3.pose.pose.position.x > f0.pose.pose.position.x);
    handle.send(Control::Shutdown);
    let summary = sim_task.await.unwrap().unwrap();
    assert!(summary.refused >= 2, "{summary:?}");
}
