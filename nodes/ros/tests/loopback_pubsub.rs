//! Two loopback participants in one process discover each other and
//! exchange data, with names resolved and remapped; a participant on two
//! addresses binds both and meets a loopback one.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::time::{Duration, Instant};

use ros2_client::{MessageTypeName, NodeOptions};
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::{DdsScope, RosNode, dds, qos};
use snn_nav_testkit::own_udp_sockets;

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

/// DDS domain of the test below (its ports: 7400 + 250 * 86 onwards).
const TWO_ADDRESSES_DOMAIN: u16 = 86;

/// A participant limited to two addresses (`--dds-interfaces 127.0.0.2`:
/// 127.0.0.2 and loopback's 127.0.0.1, both on `lo`, so nothing leaves the
/// host) listens on both, with one socket per address and port, and meets a
/// loopback-only participant in both directions.
#[test]
fn a_participant_on_two_addresses_binds_both_and_meets_a_loopback_one() {
    let two = IpAddr::V4(Ipv4Addr::new(127, 0, 0, 2));
    let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
    let scope = DdsScope::Addresses(vec![two]);
    let ctx_a = dds::context(TWO_ADDRESSES_DOMAIN, &scope).unwrap();
    // The domain's port range: this participant's listeners, none else.
    let base = 7400 + 250 * TWO_ADDRESSES_DOMAIN;
    let in_domain = |s: &SocketAddr| (base..base + 250).contains(&s.port());
    let mine: Vec<SocketAddr> = own_udp_sockets().into_iter().filter(in_domain).collect();
    // Discovery and user traffic, unicast, each on both addresses; no
    // multicast listener (`lo` has no multicast).
    assert_eq!(mine.len(), 4, "{mine:?}");
    assert!(
        mine.iter().all(|s| s.ip() == two || s.ip() == lo),
        "{mine:?}"
    );
    for port in [mine[0].port(), mine[1].port()] {
        let on: Vec<IpAddr> = mine
            .iter()
            .filter(|s| s.port() == port)
            .map(|s| s.ip())
            .collect();
        assert_eq!(on.len(), 2, "port {port} on both addresses: {mine:?}");
    }

    let ctx_b = dds::context(TWO_ADDRESSES_DOMAIN, &DdsScope::Loopback).unwrap();
    let ty = || MessageTypeName::new("std_msgs", "String");
    let mut a = RosNode::new(&ctx_a, "/", "on_two", vec![], NodeOptions::new()).unwrap();
    let mut b = RosNode::new(&ctx_b, "/", "on_lo", vec![], NodeOptions::new()).unwrap();
    let a_to_b = a
        .publisher::<String>("a_to_b", ty(), qos::reliable())
        .unwrap();
    let b_from_a = b
        .subscription::<String>("a_to_b", ty(), qos::reliable())
        .unwrap();
    let b_to_a = b
        .publisher::<String>("b_to_a", ty(), qos::reliable())
        .unwrap();
    let a_from_b = a
        .subscription::<String>("b_to_a", ty(), qos::reliable())
        .unwrap();

    let deadline = Instant::now() + Duration::from_secs(10);
    let (mut at_b, mut at_a) = (None, None);
    while (at_b.is_none() || at_a.is_none()) && Instant::now() < deadline {
        a_to_b.publish("from a".to_owned()).unwrap();
        b_to_a.publish("from b".to_owned()).unwrap();
        std::thread::sleep(Duration::from_millis(20));
        if let Some((msg, _)) = b_from_a.take().unwrap() {
            at_b = Some(msg);
        }
        if let Some((msg, _)) = a_from_b.take().unwrap() {
            at_a = Some(msg);
        }
    }
    assert_eq!(
        at_b.as_deref(),
        Some("from a"),
        "a to b: nothing within 10 s"
    );
    assert_eq!(
        at_a.as_deref(),
        Some("from b"),
        "b to a: nothing within 10 s"
    );
}
