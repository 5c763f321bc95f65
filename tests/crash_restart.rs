//! Crash and restart, with the nodes as separate OS processes (`snn-nav node
//! simulator|brain`), in real time:
//!
//! 1. the brain is killed (SIGKILL) mid-episode: the simulator's watchdog
//!    stops the robot; the brain restarts from its last checkpoint and the
//!    robot moves again;
//! 2. the simulator is killed: the brain stops commanding motion and pauses;
//!    the simulator restarts and the brain drives again;
//! 3. SIGTERM: the brain saves its state file and exits cleanly.

mod common;

use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{client_node, context};
use futures::StreamExt;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::Twist;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_ros::qos;
use snn_nav_testkit::Running;

const DOMAIN: u16 = 81;
const LIMIT: Duration = Duration::from_secs(120);

fn node(which: &str, ros_args: &[String]) -> Running {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    cmd.args(["node", which, "--ros-args"])
        .args(ros_args)
        .env("ROS_DOMAIN_ID", DOMAIN.to_string())
        .env("RUST_LOG", "info")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    Running::spawn(format!("snn-nav node {which}"), cmd, LIMIT)
}

fn signal(p: &Running, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &p.id().to_string()])
        .status()
        .expect("kill")
        .success();
    assert!(ok, "kill {sig} {}", p.id());
}

/// Waits until `f` holds, polling every 20 ms, or panics naming `what`.
async fn until(what: &str, limit: Duration, f: impl Fn() -> bool) -> Duration {
    let t0 = Instant::now();
    while !f() {
        assert!(
            t0.elapsed() < limit,
            "timed out after {limit:?} waiting for {what}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    t0.elapsed()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn nodes_survive_crashes_and_restarts() {
    let dir = tempfile::tempdir().unwrap();
    let ckpt = dir.path().join("checkpoints");
    let state = dir.path().join("brain.state");
    let sim_args: Vec<String> = ["time_mode:=realtime", "watchdog_timeout:=0.5"]
        .iter()
        .flat_map(|p| ["-p".to_owned(), p.to_string()])
        .collect();
    let brain_args: Vec<String> = [
        "time_mode:=realtime".to_owned(),
        format!("checkpoint.dir:={}", ckpt.display()),
        "checkpoint.interval:=0.5".into(),
        format!("state_file:={}", state.display()),
    ]
    .iter()
    .flat_map(|p| ["-p".to_owned(), p.clone()])
    .collect();

    // Watch the robot and the commands from this process.
    let ctx = context(DOMAIN);
    let mut me = client_node(&ctx, "/", "watcher");
    let odom = me
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let cmd = me
        .subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    // (time, linear speed) of the last odometry and command seen.
    let speed = Arc::new(Mutex::new((Instant::now(), f64::NAN)));
    let commanded = Arc::new(Mutex::new((Instant::now(), f64::NAN)));
    let s = speed.clone();
    tokio::spawn(async move {
        let mut st = Box::pin(odom.async_stream());
        while let Some(Ok((o, _))) = st.next().await {
            *s.lock().unwrap() = (Instant::now(), o.twist.twist.linear.x);
        }
    });
    let c = commanded.clone();
    tokio::spawn(async move {
        let mut st = Box::pin(cmd.async_stream());
        while let Some(Ok((t, _))) = st.next().await {
            *c.lock().unwrap() = (Instant::now(), t.linear.x);
        }
    });
    let moving = || {
        let (t, v) = *speed.lock().unwrap();
        t.elapsed() < Duration::from_millis(200) && v > 0.05
    };

    let mut sim = node("simulator", &sim_args);
    let mut brain = node("brain", &brain_args);
    until(
        "the brain to drive the robot",
        Duration::from_secs(30),
        moving,
    )
    .await;
    // A finished checkpoint, not the temporary file of one being written
    // (killing the brain then would leave nothing to resume from).
    until("a checkpoint", Duration::from_secs(10), || {
        std::fs::read_dir(&ckpt).is_ok_and(|d| {
            d.flatten()
                .any(|e| e.path().extension().is_some_and(|x| x == "ckpt"))
        })
    })
    .await;

    // 1. Kill the brain: the watchdog stops the robot, and it stays stopped.
    signal(&brain, "-KILL");
    brain.wait();
    let stopped_after = until(
        "the watchdog to stop the robot",
        Duration::from_secs(5),
        || {
            let (t, v) = *speed.lock().unwrap();
            t.elapsed() < Duration::from_millis(200) && v == 0.0
        },
    )
    .await;
    tokio::time::sleep(Duration::from_millis(700)).await;
    assert_eq!(
        speed.lock().unwrap().1,
        0.0,
        "stays stopped without a brain"
    );
    eprintln!("robot stopped {stopped_after:?} after the brain was killed");
    // Restart: it resumes from the last checkpoint and drives again.
    let mut brain = node("brain", &brain_args);
    until(
        "the restarted brain to drive",
        Duration::from_secs(30),
        moving,
    )
    .await;

    // 2. Kill the simulator: the brain commands no motion while it is gone.
    signal(&sim, "-KILL");
    sim.wait();
    until(
        "the brain to stop commanding",
        Duration::from_secs(5),
        || {
            let (t, v) = *commanded.lock().unwrap();
            t.elapsed() < Duration::from_millis(200) && v == 0.0
        },
    )
    .await;
    let sim = node("simulator", &sim_args);
    until(
        "the brain to drive the new simulator",
        Duration::from_secs(30),
        moving,
    )
    .await;

    // 3. SIGTERM: a clean stop that saves the state file.
    signal(&brain, "-TERM");
    let out = brain.wait();
    let log = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "brain exit {}:\n{log}", out.status);
    assert!(log.contains("resumed from checkpoint"), "{log}");
    assert!(log.contains("saved network state"), "{log}");
    let bytes = std::fs::read(&state).unwrap();
    assert!(!bytes.is_empty());
    drop(sim);
}
