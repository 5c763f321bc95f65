//! The brain against a robot driver built on another ROS 2 distribution: a
//! stand-in robot that publishes `sensor_msgs/Range` in Humble's layout (no
//! `variance`), best effort with depth 1 as the Thymio driver does, and
//! takes only `geometry_msgs/TwistStamped` on `cmd_vel` (as Jazzy's
//! diff_drive_controller). The brain reads the ranges, answers every frame
//! with a stamped command of that frame's stamp in `base_link`, and drives.

mod common;

use std::time::{Duration, Instant};

use common::{client_node, context};
use futures::StreamExt;
use snn_nav_brain_node::BrainNode;
use snn_nav_config::{BrainParams, SimulatorParams};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::TwistStamped;
use snn_nav_msgs::msg::ColourReading;
use snn_nav_msgs::sensor_msgs::{Range, RangeHumble};
use snn_nav_ros::qos;
use snn_nav_wire::sensors::{colour_message, range_message};
use snn_nav_wire::time::stamp_ns;
use snn_nav_world::{Scenario, World};

const DOMAIN: u16 = 52;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn brain_drives_a_humble_range_twist_stamped_robot() {
    let brain_ctx = context(DOMAIN);
    let bp = snn_nav_config::load::<BrainParams>(
        "/",
        "brain",
        &[],
        &[
            "cmd_vel_type:=twist_stamped".into(),
            "require_reward:=false".into(),
            "sensor_qos.depth:=1".into(),
        ],
    )
    .unwrap();
    let (brain, brain_handle) = BrainNode::new(&brain_ctx, "/", "brain", vec![], bp).unwrap();
    let brain_task = tokio::spawn(brain.run());

    let world_cfg = snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], &[])
        .unwrap()
        .world;
    let mut world = World::new(&world_cfg, Scenario::generate(&world_cfg, 5).unwrap(), 1).unwrap();
    let robot_ctx = context(DOMAIN);
    let mut n = client_node(&robot_ctx, "/", "humble_robot");
    let s = qos::sensor_data_with(false, 1);
    let us = [
        n.publisher::<RangeHumble>("ultrasonic/left", RangeHumble::type_name(), s.clone())
            .unwrap(),
        n.publisher::<RangeHumble>("ultrasonic/right", RangeHumble::type_name(), s.clone())
            .unwrap(),
    ];
    assert_eq!(RangeHumble::dds_type_name(), Range::dds_type_name());
    let colour = [
        n.publisher::<ColourReading>("colour/left", ColourReading::type_name(), s.clone())
            .unwrap(),
        n.publisher::<ColourReading>("colour/right", ColourReading::type_name(), s)
            .unwrap(),
    ];
    let cmd = n
        .subscription::<TwistStamped>("cmd_vel", TwistStamped::type_name(), qos::reliable())
        .unwrap();

    let c = &world_cfg.colour;
    let publish = |world: &mut World, ns: u64| {
        let r = world.sense();
        for side in 0..2 {
            let m = range_message(ns, "ultrasonic", &r.ultrasonic[side], 0.0);
            us[side].publish(RangeHumble::from(&m)).unwrap();
            colour[side]
                .publish(colour_message(
                    ns,
                    "colour",
                    &r.colour[side],
                    c.field_of_view,
                    c.max_range,
                ))
                .unwrap();
        }
    };

    let start = world.pose();
    let mut stream = Box::pin(cmd.async_stream());
    let mut ns = 0u64;
    let mut answered = 0;
    let mut moving = 0;
    let deadline = Instant::now() + Duration::from_secs(60);
    while answered < 400 {
        assert!(Instant::now() < deadline, "only {answered} frames answered");
        publish(&mut world, ns);
        match tokio::time::timeout(Duration::from_millis(250), stream.next()).await {
            Ok(Some(Ok((t, _)))) => {
                // The answer to this frame: its stamp, the robot's frame.
                assert_eq!(stamp_ns(&t.header), ns, "stamped with the frame it answers");
                assert_eq!(t.header.frame_id, "base_link");
                if t.twist.linear.x > 0.0 {
                    moving += 1;
                }
                world
                    .set_twist(t.twist.linear.x, t.twist.angular.z)
                    .unwrap();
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
    assert!(
        moving > answered / 2,
        "{moving} of {answered} commands drive forward"
    );
    brain_handle.shutdown();
    let summary = brain_task.await.unwrap().unwrap();
    assert_eq!(
        summary.dropped, 0,
        "no Humble reading was refused: {summary:?}"
    );
    assert!(summary.ticks as usize >= answered, "{summary:?}");
}
