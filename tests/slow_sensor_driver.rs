//! A simulator publishing its sensors at 10 Hz, as a slow robot driver
//! does (`sensor_period:=0.1`, realtime), and the brain in realtime over
//! DDS: the sensors come at a tenth of the control rate, odometry at the
//! full rate, and the brain still commands every period and drives.

mod common;

use std::time::{Duration, Instant};

use common::{client_node, collect, context};
use snn_nav_brain_node::BrainNode;
use snn_nav_config::{BrainParams, SimulatorParams};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::Twist;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_ros::qos;
use snn_nav_simulator_node::{Control, SimulatorNode};

const DOMAIN: u16 = 195;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_brain_drives_a_robot_whose_sensors_come_at_10_hz() {
    let o = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let sim_p = snn_nav_config::load::<SimulatorParams>(
        "/",
        "simulator",
        &[],
        &o(&[
            "time_mode:=realtime",
            "sensor_period:=0.1",
            "world.episode.timeout:=30.0",
        ]),
    )
    .unwrap();
    let brain_p = snn_nav_config::load::<BrainParams>(
        "/",
        "brain",
        &[],
        &o(&["time_mode:=realtime", "require_reward:=false"]),
    )
    .unwrap();
    let watch_ctx = context(DOMAIN);
    let mut w = client_node(&watch_ctx, "/", "watcher");
    let us = collect(
        w.subscription::<Range>("ultrasonic/left", Range::type_name(), qos::sensor_data())
            .unwrap(),
    );
    let odom = collect(
        w.subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
            .unwrap(),
    );
    let cmds = collect(
        w.subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
            .unwrap(),
    );
    let sim_ctx = context(DOMAIN);
    let brain_ctx = context(DOMAIN);
    let (sim, sim_h) = SimulatorNode::new(&sim_ctx, "/", "simulator", vec![], sim_p).unwrap();
    let (brain, brain_h) = BrainNode::new(&brain_ctx, "/", "brain", vec![], brain_p).unwrap();
    let sim_task = tokio::spawn(sim.run());
    let brain_task = tokio::spawn(brain.run());

    // Until the brain drives (discovery, its first complete frame).
    let deadline = Instant::now() + Duration::from_secs(15);
    while !cmds.lock().unwrap().iter().any(|c| c.linear.x > 0.05) {
        assert!(Instant::now() < deadline, "the brain never drove");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let (us0, odom0, cmd0) = (
        us.lock().unwrap().len(),
        odom.lock().unwrap().len(),
        cmds.lock().unwrap().len(),
    );
    tokio::time::sleep(Duration::from_secs(3)).await;
    let (us1, odom1, cmd1) = (
        us.lock().unwrap().len(),
        odom.lock().unwrap().len(),
        cmds.lock().unwrap().len(),
    );
    brain_h.shutdown();
    sim_h.send(Control::Shutdown);
    let _ = brain_task.await;
    let _ = sim_task.await;

    let (us_n, odom_n, cmd_n) = (us1 - us0, odom1 - odom0, cmd1 - cmd0);
    // Odometry every 10 ms, sensors every 100 ms (counts of one window of
    // wall time on a loaded machine: ratios, not rates).
    assert!(odom_n >= 100, "{odom_n} odometry messages in 3 s");
    let ratio = us_n as f64 / odom_n as f64;
    assert!(
        (0.07..=0.13).contains(&ratio),
        "{us_n} ranges for {odom_n} odometry messages"
    );
    // The brain runs its 10 ms period on held readings: many commands per
    // reading, and it keeps driving between them.
    assert!(cmd_n >= 4 * us_n, "{cmd_n} commands for {us_n} readings");
    let recent: Vec<f64> = cmds.lock().unwrap()[cmd0..cmd1]
        .iter()
        .map(|c| c.linear.x)
        .collect();
    let driving = recent.iter().filter(|v| **v > 0.05).count();
    assert!(
        driving * 2 >= recent.len(),
        "stopped between readings: {recent:?}"
    );
}
