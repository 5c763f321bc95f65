//! A subscription registered with a caller's mio poll is reported ready
//! when samples arrive, and a sample that arrived before the registration
//! is reported at once. (rustdds only writes a subscription's wake-up byte
//! while a poll has it registered: vendor/rustdds/SNN-NAV.md.)

use std::time::{Duration, Instant};

use mio::{Events, Interest, Poll, Token};
use ros2_client::{MessageTypeName, NodeOptions};
use snn_nav_ros::{DdsScope, RosNode, dds, qos};

const DOMAIN: u16 = 197;

/// Whether `poll` reports `token` within `within`.
fn ready(poll: &mut Poll, token: Token, within: Duration) -> bool {
    let mut events = Events::with_capacity(8);
    let deadline = Instant::now() + within;
    while Instant::now() < deadline {
        poll.poll(&mut events, Some(Duration::from_millis(20)))
            .unwrap();
        if events.iter().any(|e| e.token() == token) {
            return true;
        }
    }
    false
}

#[test]
fn a_registered_subscription_is_reported_ready() {
    let ctx_a = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let ctx_b = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let ty = || MessageTypeName::new("std_msgs", "String");
    let mut talker = RosNode::new(&ctx_a, "/", "talker", vec![], NodeOptions::new()).unwrap();
    let mut listener = RosNode::new(&ctx_b, "/", "listener", vec![], NodeOptions::new()).unwrap();
    let publisher = talker
        .publisher::<String>("chatter", ty(), qos::reliable())
        .unwrap();
    let mut early = listener
        .subscription::<String>("chatter", ty(), qos::reliable())
        .unwrap();
    let mut late = listener
        .subscription::<String>("chatter", ty(), qos::reliable())
        .unwrap();
    let mut poll = Poll::new().unwrap();
    let (early_token, late_token) = (Token(1), Token(2));
    poll.registry()
        .register(&mut early, early_token, Interest::READABLE)
        .unwrap();

    // Samples published before discovery matches are lost: publish until
    // the poll reports one, within a bound. (A registration is reported
    // once at once, sample or not, as mio allows: readiness is a hint.)
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut got = None;
    while got.is_none() && Instant::now() < deadline {
        publisher.publish("hello".to_owned()).unwrap();
        if ready(&mut poll, early_token, Duration::from_millis(100)) {
            got = early.take().unwrap().map(|(m, _)| m);
        }
    }
    assert_eq!(
        got.as_deref(),
        Some("hello"),
        "no sample reported within 10 s"
    );
    while early.take().unwrap().is_some() {}

    // The next sample is reported again.
    publisher.publish("again".to_owned()).unwrap();
    assert!(
        ready(&mut poll, early_token, Duration::from_secs(5)),
        "a later sample was not reported"
    );

    // `late` has held samples since before its registration: reported at
    // once, though none arrives after it.
    std::thread::sleep(Duration::from_millis(200));
    poll.registry()
        .register(&mut late, late_token, Interest::READABLE)
        .unwrap();
    assert!(
        ready(&mut poll, late_token, Duration::from_secs(1)),
        "samples held before the registration were not reported"
    );
    assert!(late.take().unwrap().is_some());
}
