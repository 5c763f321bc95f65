//! Swapping the robot: the brain against a stand-in robot that only
//! publishes Range and colour topics and takes Twist (no odometry, no clock,
//! no ground-truth reward), with the reward node deriving dopamine from the
//! same sensors. The brain still drives, and still gets rewarded.

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{client_node, context};
use futures::StreamExt;
use snn_nav_brain_node::BrainNode;
use snn_nav_config::BrainParams;
use snn_nav_config::RewardParams;
use snn_nav_config::SimulatorParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::geometry_msgs::Twist;
use snn_nav_msgs::msg::{ColourReading, Reward};
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{ColorRGBA, Float32, Header};
use snn_nav_reward_node::RewardNode;
use snn_nav_ros::qos;
use snn_nav_world::{Scenario, World};

const DOMAIN: u16 = 51;

fn header(ns: u64, frame: &str) -> Header {
    Header {
        stamp: Time {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        },
        frame_id: frame.into(),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn brain_drives_a_stand_in_robot_rewarded_by_the_reward_node() {
    // The brain, lockstep, waiting for the reward of each frame.
    let brain_ctx = context(DOMAIN);
    let bp = snn_nav_config::load::<BrainParams>("/", "brain", &[], &[]).unwrap();
    let (brain, brain_handle) = BrainNode::new(&brain_ctx, "/", "brain", vec![], bp).unwrap();
    let brain_task = tokio::spawn(brain.run());
    // The reward node, from sensors only.
    let reward_ctx = context(DOMAIN);
    let rp = snn_nav_config::load::<RewardParams>("/", "reward", &[], &[]).unwrap();
    let reward_node = RewardNode::new(&reward_ctx, "/", "reward", vec![], rp).unwrap();
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let reward_task = tokio::spawn(reward_node.run(async {
        let _ = stop_rx.await;
    }));

    // The stand-in robot: some robot's own driver, with a world behind it
    // so that its readings respond to its motion. It publishes nothing but
    // ranges and colours.
    let world_cfg = snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], &[])
        .unwrap()
        .world;
    let mut world = World::new(&world_cfg, Scenario::generate(&world_cfg, 3).unwrap(), 1).unwrap();
    let robot_ctx = context(DOMAIN);
    let mut n = client_node(&robot_ctx, "/", "standin_robot");
    let s = qos::sensor_data();
    let us = [
        n.publisher::<Range>("ultrasonic/left", Range::type_name(), s.clone())
            .unwrap(),
        n.publisher::<Range>("ultrasonic/right", Range::type_name(), s.clone())
            .unwrap(),
    ];
    let colour = [
        n.publisher::<ColourReading>("colour/left", ColourReading::type_name(), s.clone())
            .unwrap(),
        n.publisher::<ColourReading>("colour/right", ColourReading::type_name(), s)
            .unwrap(),
    ];
    let cmd = n
        .subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    let rewards = Arc::new(Mutex::new(Vec::new()));
    let r = rewards.clone();
    let reward_sub = n
        .subscription::<Reward>("reward", Reward::type_name(), qos::reliable())
        .unwrap();
    tokio::spawn(async move {
        let mut st = Box::pin(reward_sub.async_stream());
        while let Some(Ok((m, _))) = st.next().await {
            r.lock().unwrap().push(m);
        }
    });
    let dopamine = Arc::new(Mutex::new(Vec::new()));
    let d = dopamine.clone();
    let da_sub = n
        .subscription::<Float32>("brain/dopamine", Float32::type_name(), qos::reliable())
        .unwrap();
    tokio::spawn(async move {
        let mut st = Box::pin(da_sub.async_stream());
        while let Some(Ok((m, _))) = st.next().await {
            d.lock().unwrap().push(m.data);
        }
    });

    let publish = |world: &mut World, ns: u64| {
        let r = world.sense();
        for side in 0..2 {
            let u = r.ultrasonic[side];
            us[side]
                .publish(Range {
                    header: header(ns, ["ultrasonic_left", "ultrasonic_right"][side]),
                    radiation_type: Range::ULTRASOUND,
                    field_of_view: u.field_of_view,
                    min_range: u.min_range,
                    max_range: u.max_range,
                    range: u.range,
                    variance: 0.0,
                })
                .unwrap();
            let c = r.colour[side];
            colour[side]
                .publish(ColourReading {
                    header: header(ns, ["colour_left", "colour_right"][side]),
                    colour: ColorRGBA {
                        r: c.colour.r,
                        g: c.colour.g,
                        b: c.colour.b,
                        a: c.colour.a,
                    },
                    intensity: c.intensity,
                    field_of_view: 3.0,
                    min_range: 0.0,
                    max_range: 6.0,
                })
                .unwrap();
        }
    };

    let start = world.pose();
    let mut stream = Box::pin(cmd.async_stream());
    let mut ns = 0u64;
    let mut answered = 0;
    let deadline = Instant::now() + Duration::from_secs(60);
    // Lockstep like a simulator would, re-sending a frame that got no answer.
    while answered < 500 {
        assert!(Instant::now() < deadline, "only {answered} frames answered");
        publish(&mut world, ns);
        match tokio::time::timeout(Duration::from_millis(250), stream.next()).await {
            Ok(Some(Ok((t, _)))) => {
                world.set_twist(t.linear.x, t.angular.z).unwrap();
                world.advance(10);
                ns += 10_000_000;
                answered += 1;
            }
            Ok(_) => panic!("command stream ended"),
            Err(_) => {} // not yet discovered: send the frame again
        }
        if world.outcome().is_some() {
            break;
        }
    }
    let end = world.pose();
    let moved = ((end.x - start.x).powi(2) + (end.y - start.y).powi(2)).sqrt();
    assert!(moved > 0.3, "the brain drove the robot {moved} m");
    // The reward node judged every frame, and the brain heard it.
    tokio::time::sleep(Duration::from_millis(200)).await;
    assert!(
        rewards.lock().unwrap().len() >= answered,
        "one reward per frame"
    );
    assert!(!dopamine.lock().unwrap().is_empty());
    brain_handle.shutdown();
    let summary = brain_task.await.unwrap().unwrap();
    assert!(summary.ticks as usize >= answered, "{summary:?}");
    let _ = stop_tx.send(());
    reward_task.await.unwrap().unwrap();
}
