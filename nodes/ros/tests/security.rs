//! DDS Security with SROS2 enclaves made by `scripts/keystore.sh`, all on
//! loopback (domains 160-169):
//!
//! - two secured participants (brain and simulator enclaves) match and
//!   exchange `cmd_vel`;
//! - an unauthenticated rustdds participant and a plain Cyclone DDS one
//!   see none of the secured topics, and what they write on `cmd_vel` and
//!   `reward` is not received (a plain reader, as control, does receive it);
//! - an authenticated participant whose permissions lack `cmd_vel` cannot
//!   publish it;
//! - a tampered `permissions.p7s`, a certificate from another CA and an
//!   expired certificate are refused with errors naming the file; Enforce
//!   with a missing enclave refuses, Permissive starts with a warning.

use std::net::Ipv4Addr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use ros2_client::{Context, MessageTypeName, NodeOptions};
use rustdds::no_key::{DataReader, DataWriter};
use rustdds::{DomainParticipant, GUID, QosPolicies, RTPSEntity, TopicKind};
use serde::{Deserialize, Serialize};
use snn_nav_ros::security::{self, SecurityError, SecurityOptions, SecurityStatus, Strategy};
use snn_nav_ros::{DdsScope, RosNode, qos};
use snn_nav_testkit::{Running, discovered_endpoints, inspect, repo_root};

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Vector3 {
    x: f64,
    y: f64,
    z: f64,
}

/// `geometry_msgs/msg/Twist`, wire-identical.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Twist {
    linear: Vector3,
    angular: Vector3,
}

fn twist(x: f64) -> Twist {
    Twist {
        linear: Vector3 { x, y: 0.0, z: 0.0 },
        angular: Vector3::default(),
    }
}

fn twist_type() -> MessageTypeName {
    MessageTypeName::new("geometry_msgs", "Twist")
}

const TWIST_DDS: &str = "geometry_msgs::msg::dds_::Twist_";

/// `scripts/keystore.sh DIR ARGS`, which must succeed.
fn keystore(dir: &Path, args: &[&str]) {
    let out = Command::new(repo_root().join("scripts/keystore.sh"))
        .arg(dir)
        .args(args)
        .output()
        .expect("run scripts/keystore.sh");
    assert!(
        out.status.success(),
        "keystore.sh {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn secured(domain: u16, ks: &Path, enclave: &str) -> Context {
    let (ctx, status) = security::context(
        domain,
        &DdsScope::Loopback,
        &SecurityOptions::enforce(ks),
        enclave,
    )
    .unwrap_or_else(|e| panic!("secured participant for {enclave}: {e}"));
    assert!(
        matches!(status, SecurityStatus::Enabled { .. }),
        "{status:?}"
    );
    ctx
}

fn node(ctx: &Context, name: &str) -> RosNode {
    RosNode::new(ctx, "/", name, vec![], NodeOptions::new()).unwrap()
}

/// Publishes `x` on `publish` until `take` returns something, within
/// `within`; what arrived, if anything.
fn exchange<T>(
    within: Duration,
    mut publish: impl FnMut(),
    mut take: impl FnMut() -> Option<T>,
) -> Option<T> {
    let deadline = Instant::now() + within;
    while Instant::now() < deadline {
        publish();
        std::thread::sleep(Duration::from_millis(50));
        if let Some(v) = take() {
            return Some(v);
        }
    }
    None
}

/// Two secured participants, brain-like and simulator-like enclaves, find
/// each other and exchange `cmd_vel` (authenticated, encrypted).
#[test]
fn secured_brain_and_simulator_exchange_cmd_vel() {
    const DOMAIN: u16 = 160;
    let ks = tempfile::tempdir().unwrap();
    keystore(
        ks.path(),
        &["--enclave", "/brain", "--enclave", "/simulator"],
    );
    let brain_ctx = secured(DOMAIN, ks.path(), "/brain");
    let sim_ctx = secured(DOMAIN, ks.path(), "/simulator");
    let mut brain = node(&brain_ctx, "brain");
    let mut sim = node(&sim_ctx, "simulator");
    let cmd = brain
        .publisher::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .unwrap();
    let sub = sim
        .subscription::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .unwrap();
    let got = exchange(
        Duration::from_secs(15),
        || cmd.publish(twist(0.25)).unwrap(),
        || sub.take().unwrap().map(|(m, _)| m),
    );
    assert_eq!(got, Some(twist(0.25)), "no cmd_vel sample within 15 s");
}

/// `std_msgs/msg/Header` and `snn_nav_msgs/msg/Reward`, wire-identical.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct Header {
    sec: i32,
    nanosec: u32,
    frame_id: String,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct Reward {
    header: Header,
    reward: f32,
    cause: u8,
}

fn reward(r: f32) -> Reward {
    Reward {
        reward: r,
        cause: 1,
        ..Reward::default()
    }
}

fn reward_type() -> MessageTypeName {
    MessageTypeName::new("snn_nav_msgs", "Reward")
}

const REWARD_DDS: &str = "snn_nav_msgs::msg::dds_::Reward_";

/// A participant without security, on loopback.
fn plain_participant(domain: u16) -> DomainParticipant {
    rustdds::DomainParticipantBuilder::new(domain)
        .with_only_networks([Ipv4Addr::LOCALHOST])
        .build()
        .unwrap()
}

fn plain_writer<T: Serialize>(
    dp: &DomainParticipant,
    topic: &str,
    type_name: &str,
) -> DataWriter<T, rustdds::CDRSerializerAdapter<T>> {
    let q = QosPolicies::from(&qos::reliable());
    let t = dp
        .create_topic(topic.into(), type_name.into(), &q, TopicKind::NoKey)
        .unwrap();
    dp.create_publisher(&q)
        .unwrap()
        .create_datawriter_no_key_cdr::<T>(&t, Some(q))
        .unwrap()
}

fn plain_reader<T: serde::de::DeserializeOwned + 'static>(
    dp: &DomainParticipant,
    topic: &str,
    type_name: &str,
) -> DataReader<T, rustdds::CDRDeserializerAdapter<T>> {
    let q = QosPolicies::from(&qos::reliable());
    let t = dp
        .create_topic(topic.into(), type_name.into(), &q, TopicKind::NoKey)
        .unwrap();
    dp.create_subscriber(&q)
        .unwrap()
        .create_datareader_no_key_cdr::<T>(&t, Some(q))
        .unwrap()
}

fn take_plain<T: serde::de::DeserializeOwned + 'static>(
    r: &mut DataReader<T, rustdds::CDRDeserializerAdapter<T>>,
) -> Option<T> {
    r.take_next_sample().unwrap().map(|s| s.into_value())
}

/// A secured brain (reward reader) and simulator (cmd_vel reader) on
/// `domain`, with the keystore they came from.
struct SecuredRobot {
    _ks: tempfile::TempDir,
    _contexts: (Context, Context),
    _nodes: (RosNode, RosNode),
    cmd_vel: ros2_client::Subscription<Twist>,
    reward: ros2_client::Subscription<Reward>,
    /// The brain's writer, to show the robot's own traffic flows.
    brain_cmd: snn_nav_ros::Pub<Twist>,
    /// The GUIDs of the two participants.
    participants: [GUID; 2],
}

impl SecuredRobot {
    fn start(domain: u16) -> Self {
        let ks = tempfile::tempdir().unwrap();
        keystore(
            ks.path(),
            &["--enclave", "/brain", "--enclave", "/simulator"],
        );
        let brain_ctx = secured(domain, ks.path(), "/brain");
        let sim_ctx = secured(domain, ks.path(), "/simulator");
        let mut brain = node(&brain_ctx, "brain");
        let mut sim = node(&sim_ctx, "simulator");
        let cmd_vel = sim
            .subscription::<Twist>("cmd_vel", twist_type(), qos::reliable())
            .unwrap();
        let reward = brain
            .subscription::<Reward>("reward", reward_type(), qos::reliable())
            .unwrap();
        let brain_cmd = brain
            .publisher::<Twist>("cmd_vel", twist_type(), qos::reliable())
            .unwrap();
        let participants = [
            brain_ctx.domain_participant().guid(),
            sim_ctx.domain_participant().guid(),
        ];
        let robot = Self {
            participants,
            _ks: ks,
            _contexts: (brain_ctx, sim_ctx),
            _nodes: (brain, sim),
            cmd_vel,
            reward,
            brain_cmd,
        };
        // The robot's own traffic flows (so that what follows is not a
        // network that delivers nothing).
        let got = exchange(
            Duration::from_secs(15),
            || robot.brain_cmd.publish(twist(0.1)).unwrap(),
            || robot.cmd_vel.take().unwrap().map(|(m, _)| m),
        );
        assert_eq!(got, Some(twist(0.1)), "secured brain -> simulator cmd_vel");
        while robot.cmd_vel.take().unwrap().is_some() {}
        robot
    }

    /// Collects what reached the secured readers other than the brain's
    /// own `twist(0.1)`.
    fn drain(&self, got: &mut Intruders) {
        while let Some((m, _)) = self.cmd_vel.take().unwrap() {
            if m != twist(0.1) {
                got.cmd_vel.push(m);
            }
        }
        while let Some((m, _)) = self.reward.take().unwrap() {
            got.reward.push(m);
        }
    }
}

/// What intruders got through to the secured robot.
#[derive(Debug, Default, PartialEq)]
struct Intruders {
    cmd_vel: Vec<Twist>,
    reward: Vec<Reward>,
}

/// Runs `step` every 20 ms for `within`.
fn for_a_while(within: Duration, mut step: impl FnMut()) {
    let deadline = Instant::now() + within;
    while Instant::now() < deadline {
        step();
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// An unauthenticated rustdds participant (no security at all) sees the
/// secured participants announce themselves but none of their topics, and
/// its `cmd_vel` and `reward` samples are not received by them; a plain
/// reader on the same domain, as control, receives them. A participant
/// secured by another keystore (a foreign CA) gets nowhere either.
#[test]
fn unauthenticated_and_foreign_participants_neither_see_nor_drive_the_robot() {
    const DOMAIN: u16 = 161;
    let robot = SecuredRobot::start(DOMAIN);

    let intruder = plain_participant(DOMAIN);
    let control = plain_participant(DOMAIN);
    let mut control_cmd = plain_reader::<Twist>(&control, "rt/cmd_vel", TWIST_DDS);
    let mut control_reward = plain_reader::<Reward>(&control, "rt/reward", REWARD_DDS);
    let cmd = plain_writer::<Twist>(&intruder, "rt/cmd_vel", TWIST_DDS);
    let rew = plain_writer::<Reward>(&intruder, "rt/reward", REWARD_DDS);
    // Publish for 3 s: the control reader must get them, the robot not.
    let (mut control_got, mut robot_got) = (Intruders::default(), Intruders::default());
    for_a_while(Duration::from_secs(3), || {
        cmd.write(twist(9.0), None).unwrap();
        rew.write(reward(1.0), None).unwrap();
        while let Some(m) = take_plain(&mut control_cmd) {
            control_got.cmd_vel.push(m);
        }
        while let Some(m) = take_plain(&mut control_reward) {
            control_got.reward.push(m);
        }
        robot.drain(&mut robot_got);
    });
    assert!(
        !control_got.cmd_vel.is_empty() && !control_got.reward.is_empty(),
        "control: the plain reader got none of the plain writers' samples: {control_got:?}"
    );
    assert_eq!(
        robot_got,
        Intruders::default(),
        "the secured robot received an unauthenticated participant's samples"
    );

    // Discovery: the intruder knows the control's endpoints (so it is not
    // blind) but no endpoint of the robot's participants, whose
    // publications and subscriptions travel on the secure discovery
    // channel only.
    let control_guid = control.guid();
    let remote = discovered_endpoints(&intruder);
    assert!(
        remote
            .iter()
            .any(|(g, t)| g.prefix == control_guid.prefix && t == "rt/cmd_vel"),
        "control: the intruder did not discover the plain reader: {remote:?}"
    );
    for (guid, topic) in &remote {
        assert!(
            !robot.participants.iter().any(|p| p.prefix == guid.prefix),
            "the unauthenticated participant discovered the robot's {topic}"
        );
    }

    // A participant of another keystore, whose own files are consistent
    // (it passes the local checks), cannot authenticate with the robot.
    let foreign = tempfile::tempdir().unwrap();
    keystore(foreign.path(), &["--enclave", "/brain"]);
    let foreign_ctx = secured(DOMAIN, foreign.path(), "/brain");
    let mut foreign_brain = node(&foreign_ctx, "brain");
    let foreign_cmd = foreign_brain
        .publisher::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .unwrap();
    let mut robot_got = Intruders::default();
    for_a_while(Duration::from_secs(3), || {
        foreign_cmd.publish(twist(7.0)).unwrap();
        robot.drain(&mut robot_got);
    });
    assert_eq!(
        robot_got,
        Intruders::default(),
        "the robot received a foreign keystore's cmd_vel"
    );
}

/// A plain Cyclone DDS participant (PyPI cyclonedds, loopback
/// configuration) lists none of the secured topics while it does list a
/// plain rustdds participant's, and its `cmd_vel` is not received by the
/// secured simulator while a plain reader gets it.
#[test]
fn plain_cyclone_participant_neither_sees_nor_drives_the_robot() {
    const DOMAIN: u16 = 162;
    let robot = SecuredRobot::start(DOMAIN);
    let control = plain_participant(DOMAIN);
    let _beacon = plain_writer::<Twist>(&control, "rt/plain_beacon", TWIST_DDS);
    let mut control_cmd = plain_reader::<Twist>(&control, "rt/cmd_vel", TWIST_DDS);

    let list = Running::spawn(
        "ros2_inspect list",
        {
            let mut c = inspect(DOMAIN, &["list", "--all", "--json", "--timeout", "3"]);
            c.env_remove("ROS_SECURITY_ENABLE");
            c
        },
        Duration::from_secs(60),
    )
    .stdout();
    assert!(
        list.contains("rt/plain_beacon"),
        "control: Cyclone did not list the plain participant's topic:\n{list}"
    );
    for secret in [
        "ros_discovery_info",
        "rt/reward",
        "rt/parameter_events",
        "rq/brain/get_parametersRequest",
    ] {
        assert!(
            !list.contains(&format!("\"{secret}\"")),
            "Cyclone DDS listed the secured topic {secret}:\n{list}"
        );
    }

    let mut publisher = Running::spawn(
        "ros2_inspect pub /cmd_vel",
        inspect(
            DOMAIN,
            &[
                "pub",
                "/cmd_vel",
                "geometry_msgs/msg/Twist",
                "{linear: {x: 9.0}}",
                "--rate",
                "20",
                "--times",
                "80",
                "-w",
                "1",
                "--timeout",
                "20",
                "-q",
            ],
        ),
        Duration::from_secs(60),
    );
    let mut control_got = 0;
    let mut robot_got = Intruders::default();
    for_a_while(Duration::from_secs(6), || {
        while let Some(m) = take_plain(&mut control_cmd) {
            assert_eq!(m, twist(9.0));
            control_got += 1;
        }
        robot.drain(&mut robot_got);
    });
    publisher.wait();
    assert!(
        control_got > 0,
        "control: the plain reader got none of Cyclone's cmd_vel"
    );
    assert_eq!(
        robot_got,
        Intruders::default(),
        "the secured simulator received Cyclone's cmd_vel"
    );
}

/// An authenticated participant whose permissions lack `cmd_vel` (the
/// reward enclave: it publishes `reward` only) cannot publish it: creating
/// the topic or writer is refused. The viewer may read everything but
/// write nothing of the robot's; the LaserScan adapter only turns `scan`
/// into the two ultrasonic ranges.
#[test]
fn authenticated_participant_without_the_grant_cannot_publish_cmd_vel() {
    const DOMAIN: u16 = 163;
    let ks = tempfile::tempdir().unwrap();
    keystore(
        ks.path(),
        &[
            "--enclave",
            "/simulator",
            "--enclave",
            "/reward",
            "--enclave",
            "/viewer",
            "--enclave",
            "/scan_to_range",
        ],
    );
    let sim_ctx = secured(DOMAIN, ks.path(), "/simulator");
    let mut sim = node(&sim_ctx, "simulator");
    let sub = sim
        .subscription::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .unwrap();

    for enclave in ["reward", "viewer", "scan_to_range"] {
        let ctx = secured(DOMAIN, ks.path(), &format!("/{enclave}"));
        let mut n = node(&ctx, enclave);
        match n.publisher::<Twist>("cmd_vel", twist_type(), qos::reliable()) {
            Err(e) => eprintln!("{enclave}: cmd_vel publisher refused: {e}"),
            Ok(p) => {
                let got = exchange(
                    Duration::from_secs(4),
                    || p.publish(twist(5.0)).unwrap(),
                    || sub.take().unwrap().map(|(m, _)| m),
                );
                panic!(
                    "{enclave} without the cmd_vel grant could create a cmd_vel publisher \
                     (received by the simulator: {got:?})"
                );
            }
        }
    }
    // The reward enclave may publish reward, the viewer may read cmd_vel.
    let reward_ctx = secured(DOMAIN, ks.path(), "/reward");
    let mut rn = node(&reward_ctx, "reward");
    rn.publisher::<Reward>("reward", reward_type(), qos::reliable())
        .expect("reward enclave publishes reward");
    assert!(
        rn.subscription::<Twist>("cmd_vel", twist_type(), qos::reliable())
            .is_err(),
        "the reward enclave may not read cmd_vel"
    );
    let viewer_ctx = secured(DOMAIN, ks.path(), "/viewer");
    let mut vn = node(&viewer_ctx, "viewer");
    vn.subscription::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .expect("the viewer reads cmd_vel");
    // The LaserScan adapter reads scan and publishes the two ranges only.
    use snn_nav_msgs::RosMessage;
    use snn_nav_msgs::sensor_msgs::{LaserScan, Range};
    let scan_ctx = secured(DOMAIN, ks.path(), "/scan_to_range");
    let mut sn = node(&scan_ctx, "scan_to_range");
    sn.subscription::<LaserScan>("scan", LaserScan::type_name(), qos::sensor_data())
        .expect("scan_to_range reads scan");
    for t in ["ultrasonic/left", "ultrasonic/right"] {
        sn.publisher::<Range>(t, Range::type_name(), qos::sensor_data())
            .unwrap_or_else(|e| panic!("scan_to_range publishes {t}: {e}"));
    }
    assert!(
        sn.publisher::<Range>("colour/left", Range::type_name(), qos::sensor_data())
            .is_err(),
        "scan_to_range may not publish colour/left"
    );
}

/// The enclave folder of `enclave` in `ks`.
fn enclave(ks: &Path, enclave: &str) -> PathBuf {
    security::enclave_dir(ks, enclave).unwrap()
}

fn secure_err(ks: &Path, which: &str) -> SecurityError {
    match security::context(
        166,
        &DdsScope::Loopback,
        &SecurityOptions::enforce(ks),
        which,
    ) {
        Ok(_) => panic!("enclave {which} was accepted"),
        Err(e) => e,
    }
}

/// What rustdds alone (without the module's checks) says of an enclave
/// folder: Ok, or its error.
fn rustdds_alone(dir: &Path) -> Result<(), String> {
    rustdds::DomainParticipantBuilder::new(167)
        .with_only_networks([Ipv4Addr::LOCALHOST])
        .builtin_security(
            rustdds::DomainParticipantSecurityConfigFiles::with_ros_default_names(
                dir,
                String::new(),
            ),
        )
        .build()
        .map(drop)
        .map_err(|e| e.to_string())
}

/// A tampered `permissions.p7s` (a topic granted in the signed text) is
/// refused, naming the file.
#[test]
fn tampered_permissions_are_refused_naming_the_file() {
    let ks = tempfile::tempdir().unwrap();
    keystore(ks.path(), &["--enclave", "/reward"]);
    let p7s = enclave(ks.path(), "/reward").join("permissions.p7s");
    let text = std::fs::read_to_string(&p7s).unwrap();
    let forged = text.replacen("<topic>rt/reward</topic>", "<topic>rt/cmd_vel</topic>", 1);
    assert_ne!(text, forged);
    std::fs::write(&p7s, forged).unwrap();
    let e = secure_err(ks.path(), "/reward");
    assert!(matches!(e, SecurityError::BadSignature { .. }), "{e}");
    assert!(e.to_string().contains(&p7s.display().to_string()), "{e}");
    eprintln!(
        "ours: {e}\nrustdds alone: {:?}",
        rustdds_alone(&enclave(ks.path(), "/reward"))
    );
    assert!(rustdds_alone(&enclave(ks.path(), "/reward")).is_err());
}

/// An identity certificate (and its key) from another keystore's CA is
/// refused, naming the certificate.
#[test]
fn certificate_from_another_ca_is_refused_naming_the_file() {
    let ks = tempfile::tempdir().unwrap();
    let other = tempfile::tempdir().unwrap();
    keystore(ks.path(), &["--enclave", "/brain"]);
    keystore(other.path(), &["--enclave", "/brain"]);
    let dir = enclave(ks.path(), "/brain");
    for f in ["cert.pem", "key.pem"] {
        std::fs::copy(enclave(other.path(), "/brain").join(f), dir.join(f)).unwrap();
    }
    let e = secure_err(ks.path(), "/brain");
    assert!(matches!(e, SecurityError::NotIssuedByCa { .. }), "{e}");
    assert!(
        e.to_string()
            .contains(&dir.join("cert.pem").display().to_string()),
        "{e}"
    );
    eprintln!("ours: {e}\nrustdds alone: {:?}", rustdds_alone(&dir));
    assert!(rustdds_alone(&dir).is_err());
}

/// Makes enclave `/brain` in `ks` with a certificate that expired in 2021
/// and a permissions grant valid until 2099 (re-signed by the permissions
/// CA, as an administrator would): only the certificate is out of date.
fn expired_brain(ks: &Path) -> PathBuf {
    keystore(
        ks,
        &[
            "--enclave",
            "/brain",
            "--not-before",
            "20200101000000Z",
            "--not-after",
            "20210101000000Z",
        ],
    );
    let dir = enclave(ks, "/brain");
    let xml = std::fs::read_to_string(dir.join("permissions.xml")).unwrap();
    let xml = xml.replace(
        "<not_after>2021-01-01T00:00:00</not_after>",
        "<not_after>2099-01-01T00:00:00</not_after>",
    );
    assert!(xml.contains("2099"), "{xml}");
    std::fs::write(dir.join("permissions.xml"), xml).unwrap();
    let status = Command::new("openssl")
        .args(["smime", "-sign", "-text", "-in"])
        .arg(dir.join("permissions.xml"))
        .arg("-out")
        .arg(dir.join("permissions.p7s"))
        .arg("-signer")
        .arg(ks.join("public/permissions_ca.cert.pem"))
        .arg("-inkey")
        .arg(ks.join("private/permissions_ca.key.pem"))
        .status()
        .unwrap();
    assert!(status.success());
    dir
}

/// An expired identity certificate is refused, naming it, even with a
/// permissions grant that is still valid. rustdds 0.15 alone does not look
/// at certificate dates: it accepts it (the module's check is what refuses).
#[test]
fn expired_certificate_is_refused_naming_the_file() {
    let ks = tempfile::tempdir().unwrap();
    let dir = expired_brain(ks.path());
    let e = secure_err(ks.path(), "/brain");
    assert!(matches!(e, SecurityError::Expired { .. }), "{e}");
    assert!(
        e.to_string()
            .contains(&dir.join("cert.pem").display().to_string()),
        "{e}"
    );
    let alone = rustdds_alone(&dir);
    eprintln!("ours: {e}\nrustdds alone: {alone:?}");
    assert!(
        alone.is_ok(),
        "rustdds now refuses an expired certificate itself ({alone:?}): \
         update the notes in nodes/ros/src/security.rs"
    );
}

/// Enforce with a missing enclave refuses to start, naming the folder;
/// Permissive starts unsecured with a warning that names it.
#[test]
fn missing_enclave_enforce_refuses_permissive_warns() {
    let ks = tempfile::tempdir().unwrap();
    keystore(ks.path(), &["--enclave", "/brain"]);
    let missing = enclave(ks.path(), "/robot9/brain");
    let e = secure_err(ks.path(), "/robot9/brain");
    assert!(matches!(e, SecurityError::MissingEnclave { .. }), "{e}");
    assert!(
        e.to_string().contains(&missing.display().to_string()),
        "{e}"
    );

    // A missing file in an existing enclave: named too.
    std::fs::remove_file(enclave(ks.path(), "/brain").join("permissions.p7s")).unwrap();
    let e = secure_err(ks.path(), "/brain");
    assert!(e.to_string().contains("permissions.p7s"), "{e}");

    let permissive = SecurityOptions {
        enable: true,
        strategy: Strategy::Permissive,
        keystore: Some(ks.path().to_owned()),
        enclave_override: None,
    };
    let (_ctx, status) =
        security::context(164, &DdsScope::Loopback, &permissive, "/robot9/brain").unwrap();
    match status {
        SecurityStatus::Unsecured { warning } => {
            assert!(
                warning.contains(&missing.display().to_string()),
                "{warning}"
            );
            assert!(warning.contains("WITHOUT security"), "{warning}");
        }
        other => panic!("Permissive with a missing enclave: {other:?}"),
    }
}

/// A known limitation, measured: rustdds 0.15 checks neither its own nor a
/// remote peer's certificate dates. A peer that skips this module's checks
/// (rustdds alone, or a modified node) and holds an expired certificate of
/// the right CA, with a valid grant, still authenticates, and our secured
/// simulator receives its `cmd_vel`. Revocation (a CRL) is not read either.
/// If this test fails, rustdds has started checking dates: drop the
/// limitation from the notes in nodes/ros/src/security.rs.
#[test]
fn limitation_rustdds_accepts_a_peer_whose_certificate_expired() {
    const DOMAIN: u16 = 165;
    let ks = tempfile::tempdir().unwrap();
    keystore(ks.path(), &["--enclave", "/simulator"]);
    let dir = expired_brain(ks.path());
    let sim_ctx = secured(DOMAIN, ks.path(), "/simulator");
    let mut sim = node(&sim_ctx, "simulator");
    let sub = sim
        .subscription::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .unwrap();
    let dp = rustdds::DomainParticipantBuilder::new(DOMAIN)
        .with_only_networks([Ipv4Addr::LOCALHOST])
        .builtin_security(
            rustdds::DomainParticipantSecurityConfigFiles::with_ros_default_names(
                &dir,
                String::new(),
            ),
        )
        .build()
        .unwrap();
    let stale_ctx = Context::from_domain_participant(dp).unwrap();
    let mut stale = node(&stale_ctx, "brain");
    let cmd = stale
        .publisher::<Twist>("cmd_vel", twist_type(), qos::reliable())
        .unwrap();
    let got = exchange(
        Duration::from_secs(10),
        || cmd.publish(twist(3.0)).unwrap(),
        || sub.take().unwrap().map(|(m, _)| m),
    );
    assert_eq!(
        got,
        Some(twist(3.0)),
        "rustdds refused a peer with an expired certificate: it now checks dates"
    );
}

/// The ROS 2 plumbing grants are enough for a node's spinner (parameter
/// services `rq/<node>/*Request`, `rr/<node>/*Reply`, `ros_discovery_info`,
/// `/clock`), and they are the enclave's own: a node named `brain` in the
/// reward enclave cannot serve `brain`'s parameters.
#[test]
fn plumbing_grants_cover_the_spinner_of_the_enclaves_own_node() {
    const DOMAIN: u16 = 169;
    let ks = tempfile::tempdir().unwrap();
    keystore(ks.path(), &["--enclave", "/brain", "--enclave", "/reward"]);
    let ctx = secured(DOMAIN, ks.path(), "/brain");
    let mut brain = node(&ctx, "brain");
    brain
        .inner_mut()
        .spinner()
        .expect("brain's spinner in the brain enclave");
    let ctx = secured(DOMAIN, ks.path(), "/reward");
    let mut impostor = node(&ctx, "brain");
    let e = impostor
        .inner_mut()
        .spinner()
        .err()
        .expect("a node named brain in the reward enclave served brain's parameters");
    assert!(format!("{e:?}").contains("rq/brain/"), "{e:?}");
}
