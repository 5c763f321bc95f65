//! The main job with DDS Security enforced (`snn-nav run --secure`): the
//! nodes, each in its own enclave of a throw-away keystore made by
//! `scripts/keystore.sh`, train and test the robot over DDS and give the
//! episodes of the same run in-process, bit for bit, while an
//! unauthenticated rustdds participant on the same domain publishes
//! `cmd_vel` and `reward` all along and discovers none of the robot's
//! endpoints. Any of its samples that got through would change the
//! episodes (or stall the lockstep). A plain reader, as control, shows that
//! the intruder's samples do go out.
//!
//! Domain 59, loopback.

use std::net::Ipv4Addr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use rustdds::{DomainParticipant, GUID, QosPolicies, RTPSEntity, TopicKind};
use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, ExperimentResult, run_experiment};
use snn_nav_launcher::{dds, secure};
use snn_nav_msgs::geometry_msgs::{Twist, Vector3};
use snn_nav_msgs::msg::Reward;
use snn_nav_ros::{DdsScope, qos};
use snn_nav_testkit::discovered_endpoints;

const DOMAIN: u16 = 59;
const TWIST_DDS: &str = "geometry_msgs::msg::dds_::Twist_";
const REWARD_DDS: &str = "snn_nav_msgs::msg::dds_::Reward_";

fn configs() -> Configs {
    let overrides = [
        "launcher:protocol.train.sim_seconds:=20.0".to_owned(),
        "launcher:protocol.test.episodes:=2".into(),
        "launcher:protocol.record.raster_seconds:=0.0".into(),
        "launcher:seed:=31".into(),
        "launcher:protocol.train.scenario_seed:=531".into(),
    ];
    Configs::load(&[], &overrides).unwrap()
}

fn in_process(c: &Configs) -> ExperimentResult {
    let mut brain = BrainController::new(c.brain.brain.clone(), c.launcher.seed, 0.0).unwrap();
    run_experiment(&c.setup(), &mut brain, true).unwrap()
}

fn plain_participant() -> DomainParticipant {
    rustdds::DomainParticipantBuilder::new(DOMAIN)
        .with_only_networks([Ipv4Addr::LOCALHOST])
        .build()
        .unwrap()
}

/// What the intruder saw of the domain, and what the control reader got.
#[derive(Debug, Default)]
struct Seen {
    /// Remote endpoints the intruder discovered: (GUID, topic).
    endpoints: Vec<(GUID, String)>,
    /// The control participant's GUID.
    control: Option<GUID>,
    /// `cmd_vel` samples the control reader received from the intruder.
    control_cmd_vel: usize,
    /// Samples the intruder wrote on each of `cmd_vel` and `reward`.
    written: usize,
}

/// Publishes a wild `cmd_vel` and a full `reward` every 10 ms until `stop`.
fn intrude(stop: Arc<AtomicBool>) -> Seen {
    let intruder = plain_participant();
    let control = plain_participant();
    let q = QosPolicies::from(&qos::reliable());
    let topic = |dp: &DomainParticipant, name: &str, ty: &str| {
        dp.create_topic(name.into(), ty.into(), &q, TopicKind::NoKey)
            .unwrap()
    };
    let publisher = intruder.create_publisher(&q).unwrap();
    let cmd = publisher
        .create_datawriter_no_key_cdr::<Twist>(&topic(&intruder, "rt/cmd_vel", TWIST_DDS), None)
        .unwrap();
    let rew = publisher
        .create_datawriter_no_key_cdr::<Reward>(&topic(&intruder, "rt/reward", REWARD_DDS), None)
        .unwrap();
    let mut control_cmd = control
        .create_subscriber(&q)
        .unwrap()
        .create_datareader_no_key_cdr::<Twist>(&topic(&control, "rt/cmd_vel", TWIST_DDS), None)
        .unwrap();
    let wild = Twist {
        linear: Vector3 {
            x: 5.0,
            y: 0.0,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: -3.0,
        },
    };
    let full = Reward {
        reward: 1.0,
        cause: Reward::TARGET_REACHED,
        ..Default::default()
    };
    let mut seen = Seen {
        control: Some(control.guid()),
        ..Default::default()
    };
    while !stop.load(Ordering::Relaxed) {
        cmd.write(wild, None).unwrap();
        rew.write(full.clone(), None).unwrap();
        seen.written += 1;
        while let Ok(Some(_)) = control_cmd.take_next_sample() {
            seen.control_cmd_vel += 1;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    seen.endpoints = discovered_endpoints(&intruder);
    seen
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn secured_main_job_equals_the_run_in_process_and_ignores_intruders() {
    let c = configs();
    let ks = tempfile::tempdir().unwrap();
    let security = secure::throwaway_keystore(&ks.path().join("keystore"), "/").unwrap();
    let place = dds::Placement {
        domain: DOMAIN,
        scope: DdsScope::Loopback,
        namespace: "/".into(),
        security,
    };

    let stop = Arc::new(AtomicBool::new(false));
    let intruder = {
        let stop = stop.clone();
        std::thread::spawn(move || intrude(stop))
    };
    let secured = dds::run_dds(&c, &place, true).await.unwrap();
    stop.store(true, Ordering::Relaxed);
    let seen = intruder.join().unwrap();

    let alone = tokio::task::spawn_blocking(move || in_process(&configs()))
        .await
        .unwrap();
    for (phase, x, y) in [
        ("train", &secured.train, &alone.train),
        ("test", &secured.test, &alone.test),
    ] {
        assert!(!y.episodes.is_empty(), "{phase}: no episodes in-process");
        assert_eq!(x.episodes.len(), y.episodes.len(), "{phase}");
        for (e, f) in x.episodes.iter().zip(&y.episodes) {
            assert_eq!(
                (e.outcome, e.duration, e.path_length),
                (f.outcome, f.duration, f.path_length),
                "{phase} episode {}",
                e.episode
            );
        }
    }

    // The intruder was heard by a plain reader all along...
    assert!(
        seen.written > 50,
        "the intruder wrote only {}",
        seen.written
    );
    assert!(
        seen.control_cmd_vel > 0,
        "control: the plain reader got none of the intruder's cmd_vel"
    );
    // ...and discovered the control's reader, but no endpoint of anyone
    // else: the robot's endpoints travel on the secure discovery channel.
    let control = seen.control.unwrap();
    assert!(
        seen.endpoints
            .iter()
            .any(|(g, t)| g.prefix == control.prefix && t == "rt/cmd_vel"),
        "control: the intruder did not discover the plain reader: {:?}",
        seen.endpoints
    );
    let robots: Vec<&String> = seen
        .endpoints
        .iter()
        .filter(|(g, _)| g.prefix != control.prefix)
        .map(|(_, t)| t)
        .collect();
    assert!(
        robots.is_empty(),
        "the unauthenticated participant discovered the robot's {robots:?}"
    );
}
