//! Every DDS socket of the process is bound to loopback. Two robots run in
//! this process, each its simulator, brain and the launcher's listener (one
//! of them with DDS Security enforced, a throw-away keystore), plus a
//! reward node. The plain robot runs a short training phase, so that
//! discovery and data flowed over those sockets (secured participants
//! meeting is `nodes/ros/tests/security.rs`'s). Then the process's UDP sockets are
//! listed (the socket inodes of `/proc/self/fd`, looked up in
//! `/proc/net/udp` and `/proc/net/udp6`): none may be bound to the wildcard
//! address (`0.0.0.0` or `::`), all must be on 127.0.0.1.
//!
//! DDS domains 84 (plain) and 85 (secured).

use std::net::{IpAddr, Ipv4Addr};

use snn_nav_brain::Phase;
use snn_nav_config::{Configs, RewardParams};
use snn_nav_launcher::{dds, secure};
use snn_nav_reward_node::RewardNode;
use snn_nav_ros::DdsScope;
use snn_nav_session::ScenarioSource;
use snn_nav_testkit::own_udp_sockets;

const DOMAIN: u16 = 84;
const SECURE_DOMAIN: u16 = 85;

fn configs() -> Configs {
    Configs::load(
        &[],
        &["launcher:protocol.record.raster_seconds:=0.0".to_owned()],
    )
    .unwrap()
}

/// A robot in `namespace` runs two simulated seconds of training: its
/// nodes have discovered each other and exchanged data.
async fn short_run(r: &mut dds::Running) {
    r.phase(
        Phase::Train,
        ScenarioSource::Generated {
            seed: 7,
            episodes: None,
        },
        Some(2.0),
        None,
        true,
    )
    .await
    .unwrap();
    assert!(r.simulator().status().time_ns >= 2_000_000_000);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_dds_socket_is_bound_to_loopback() {
    let before = own_udp_sockets();
    assert!(before.is_empty(), "UDP sockets before any DDS: {before:?}");

    let c = configs();
    let plain = dds::Placement {
        domain: DOMAIN,
        scope: DdsScope::Loopback,
        namespace: "/robot1".into(),
        security: Default::default(),
    };
    let keys = tempfile::tempdir().unwrap();
    let secured = dds::Placement {
        domain: SECURE_DOMAIN,
        scope: DdsScope::Loopback,
        namespace: "/robot2".into(),
        security: secure::throwaway_keystore(&keys.path().join("keystore"), "/robot2").unwrap(),
    };
    let mut one = dds::start(&c, &plain).await.unwrap();
    let two = dds::start(&c, &secured).await.unwrap();

    let reward_ctx = snn_nav_ros::dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let rp = snn_nav_config::load::<RewardParams>("/robot3", "reward", &[], &[]).unwrap();
    let reward = RewardNode::new(&reward_ctx, "/robot3", "reward", vec![], rp).unwrap();
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let reward_task = tokio::spawn(reward.run(async {
        let _ = stop_rx.await;
    }));

    let t = std::time::Instant::now();
    short_run(&mut one).await;
    println!("plain robot: short run in {:?}", t.elapsed());

    let sockets = own_udp_sockets();
    println!("{} UDP sockets of this process:", sockets.len());
    for s in &sockets {
        println!("  {s}");
    }
    // 7 participants, each with at least its two unicast listeners and a
    // unicast sender.
    assert!(sockets.len() >= 21, "too few sockets found: {sockets:?}");
    let wildcard: Vec<_> = sockets.iter().filter(|s| s.ip().is_unspecified()).collect();
    assert!(
        wildcard.is_empty(),
        "bound to every interface: {wildcard:?}"
    );
    let elsewhere: Vec<_> = sockets
        .iter()
        .filter(|s| s.ip() != IpAddr::V4(Ipv4Addr::LOCALHOST))
        .collect();
    assert!(elsewhere.is_empty(), "not on 127.0.0.1: {elsewhere:?}");

    let _ = stop_tx.send(());
    reward_task.await.unwrap().unwrap();
    one.stop().await.unwrap();
    two.stop().await.unwrap();
}
