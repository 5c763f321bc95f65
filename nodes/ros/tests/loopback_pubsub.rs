//! Two loopback participants in one process discover each other and
//! exchange data, with names resolved and remapped.

use std::time::{Duration, Instant};

use ros2_client::{MessageTypeName, NodeOptions};
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::{DdsScope, RosNode, dds, qos};

const DOMAIN: u16 = 120;

#[test]
fn loopback_participants_exchange_data() {
    let ctx_a = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let ctx_b = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let ty = || MessageTypeName::new("std_msgs", "String");
    let mut talker = RosNode::new(&ctx_a, "/robot1", "talker", vec![], NodeOptions::new()).unwrap();
    let rules = vec![RemapRule::parse("heard:=/robot1/chatter").unwrap()];
    let mut listener = RosNode::new(&ctx_b, "/", "listener", rules, NodeOptions::new()).unwrap();
    assert_eq!(talker.resolve("chatter").unwrap(), "/robot1/chatter");
    assert_eq!(listener.resolve("heard").unwrap(), "/robot1/chatter");

    let publisher = talker
        .publisher::<String>("chatter", ty(), qos::reliable())
        .unwrap();
    let subscription = listener
        .subscription::<String>("heard", ty(), qos::reliable())
        .unwrap();

    // Samples published before discovery matches are lost: publish until one
    // arrives, within a bound.
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut got = None;
    while got.is_none() && Instant::now() < deadline {
        publisher.publish("hello".to_owned()).unwrap();
        std::thread::sleep(Duration::from_millis(20));
        if let Some((msg, _info)) = subscription.take().unwrap() {
            got = Some(msg);
        }
    }
    assert_eq!(got.as_deref(), Some("hello"), "no sample within 10 s");
}
