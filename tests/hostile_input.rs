//! Hostile input from the network: any participant on the domain can
//! publish anything. Raw garbage (random bytes, truncated CDR, absurd
//! sequence lengths) on the nodes' input topics is dropped with a
//! rate-limited warning naming the topic, and valid traffic is still served;
//! a reward topic flooded at 10 kHz neither stalls the brain nor lets
//! dopamine leave its bounds.

mod common;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{client_node, context, corridor_scenario, write_scenarios};
use futures::StreamExt;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rustdds::no_key::DataWriter;
use rustdds::{DomainParticipant, QosPolicies, RepresentationIdentifier, TopicKind};
use snn_nav_brain_node::BrainNode;
use snn_nav_config::BrainParams;
use snn_nav_config::SimulatorParams;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::geometry_msgs::{Twist, Vector3};
use snn_nav_msgs::msg::{ColourReading, Reward};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{ColorRGBA, Float32, Header};
use snn_nav_ros::qos;
use snn_nav_simulator_node::{Control, SimulatorNode};

/// Writes payload bodies as they are (the encapsulation header is rustdds').
struct RawBytes;

impl rustdds::no_key::SerializerAdapter<Vec<u8>> for RawBytes {
    type Error = std::convert::Infallible;
    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }
    fn to_bytes(v: &Vec<u8>) -> Result<bytes::Bytes, Self::Error> {
        Ok(bytes::Bytes::from(v.clone()))
    }
}

/// A writer of raw bytes on a ROS topic, with the ROS type name peers
/// match on.
fn raw_writer(
    dp: &DomainParticipant,
    topic: &str,
    type_name: String,
    reliable: bool,
) -> DataWriter<Vec<u8>, RawBytes> {
    let profile = if reliable {
        qos::reliable()
    } else {
        qos::sensor_data()
    };
    let q = QosPolicies::from(&profile);
    let t = dp
        .create_topic(format!("rt{topic}"), type_name, &q, TopicKind::NoKey)
        .unwrap();
    dp.create_publisher(&q)
        .unwrap()
        .create_datawriter_no_key::<Vec<u8>, RawBytes>(&t, Some(q))
        .unwrap()
}

fn loopback_participant(domain: u16) -> DomainParticipant {
    rustdds::DomainParticipantBuilder::new(domain)
        .with_only_networks([std::net::Ipv4Addr::LOCALHOST])
        .build()
        .unwrap()
}

/// Garbage payloads: random bytes of many lengths, valid encodings cut
/// short, and sequence lengths of four billion.
fn garbage(rng: &mut Xoshiro256PlusPlus) -> Vec<Vec<u8>> {
    let mut v: Vec<Vec<u8>> = (0..40)
        .map(|_| {
            let n = rng.random_range(0..600);
            (0..n).map(|_| rng.random()).collect()
        })
        .collect();
    let valid = snn_nav_msgs::to_cdr(&Odometry::default()).unwrap();
    for cut in [0, 3, 7, 20, 100, 300] {
        v.push(valid[4..(4 + cut).min(valid.len())].to_vec());
    }
    let mut absurd = vec![0u8; 12];
    absurd.extend(u32::MAX.to_le_bytes());
    v.push(absurd);
    v
}

fn twist(x: f64) -> Twist {
    Twist {
        linear: Vector3 { x, y: 0.0, z: 0.0 },
        angular: Vector3::default(),
    }
}

/// The simulator keeps stepping on valid commands while garbage arrives on
/// `cmd_vel` and `wheel_commands`.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn simulator_survives_garbage_commands() {
    const DOMAIN: u16 = 61;
    let dir = tempfile::tempdir().unwrap();
    let file = write_scenarios(dir.path(), vec![corridor_scenario()]);
    let p = snn_nav_config::load::<SimulatorParams>(
        "/",
        "simulator",
        &[],
        &[
            "time_mode:=lockstep".into(),
            format!("episodes.scenario_file:={file}"),
        ],
    )
    .unwrap();
    let ctx = context(DOMAIN);
    let (sim, handle) = SimulatorNode::new(&ctx, "/", "simulator", vec![], p).unwrap();
    let task = tokio::spawn(sim.run());

    let dp = loopback_participant(DOMAIN);
    let bad_cmd = raw_writer(&dp, "/cmd_vel", Twist::dds_type_name(), true);
    let bad_wheels = raw_writer(
        &dp,
        "/wheel_commands",
        snn_nav_msgs::std_msgs::Float64MultiArray::dds_type_name(),
        true,
    );
    let client_ctx = context(DOMAIN);
    let mut c = client_node(&client_ctx, "/", "client");
    let cmd = c
        .publisher::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    let odom = c
        .subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())
        .unwrap();
    let mut stream = Box::pin(odom.async_stream());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(61);
    let mut last = 0u64;
    let mut frames = 0;
    let deadline = Instant::now() + Duration::from_secs(30);
    while frames < 50 {
        assert!(Instant::now() < deadline, "only {frames} frames stepped");
        for g in garbage(&mut rng).into_iter().take(5) {
            let _ = bad_cmd.write(g.clone(), None);
            let _ = bad_wheels.write(g, None);
        }
        cmd.publish(twist(0.1)).unwrap();
        if let Ok(Some(Ok((o, _)))) =
            tokio::time::timeout(Duration::from_millis(500), stream.next()).await
        {
            let t = o.header.stamp.sec as u64 * 1_000_000_000 + u64::from(o.header.stamp.nanosec);
            if t > last {
                last = t;
                frames += 1;
            }
        }
    }
    handle.send(Control::Shutdown);
    task.await.unwrap().unwrap();
}

fn header(ns: u64, frame: &str) -> Header {
    Header {
        stamp: Time {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        },
        frame_id: frame.into(),
    }
}

/// Realtime brain, fed sensors at 100 Hz by a fake robot, garbage on every
/// input topic, and a reward flood of 10 kHz (+5 each, far beyond the
/// dopamine bound): it keeps commanding at its own rate and its dopamine
/// stays within [-1, 1].
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn brain_survives_garbage_and_a_reward_flood() {
    const DOMAIN: u16 = 62;
    let ctx = context(DOMAIN);
    let p = snn_nav_config::load::<BrainParams>("/", "brain", &[], &["time_mode:=realtime".into()])
        .unwrap();
    let (brain, handle) = BrainNode::new(&ctx, "/", "brain", vec![], p).unwrap();
    let task = tokio::spawn(brain.run());

    let robot_ctx = context(DOMAIN);
    let mut n = client_node(&robot_ctx, "/", "robot");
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
    let reward = n
        .publisher::<Reward>("reward", Reward::type_name(), qos::reliable())
        .unwrap();
    let cmds = Arc::new(Mutex::new(Vec::<Instant>::new()));
    let c2 = cmds.clone();
    let cmd_sub = n
        .subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
        .unwrap();
    tokio::spawn(async move {
        let mut st = Box::pin(cmd_sub.async_stream());
        while let Some(Ok(_)) = st.next().await {
            c2.lock().unwrap().push(Instant::now());
        }
    });
    let da = Arc::new(Mutex::new(Vec::<f32>::new()));
    let d2 = da.clone();
    let da_sub = n
        .subscription::<Float32>("brain/dopamine", Float32::type_name(), qos::reliable())
        .unwrap();
    tokio::spawn(async move {
        let mut st = Box::pin(da_sub.async_stream());
        while let Some(Ok((m, _))) = st.next().await {
            d2.lock().unwrap().push(m.data);
        }
    });

    let dp = loopback_participant(DOMAIN);
    let raw: Vec<_> = [
        ("/ultrasonic/left", Range::dds_type_name(), false),
        ("/colour/right", ColourReading::dds_type_name(), false),
        ("/reward", Reward::dds_type_name(), true),
        (
            "/brain/phase",
            snn_nav_msgs::std_msgs::String::dds_type_name(),
            true,
        ),
    ]
    .into_iter()
    .map(|(t, ty, rel)| raw_writer(&dp, t, ty, rel))
    .collect();

    // Sensors at 100 Hz from a task of their own.
    let robot = tokio::spawn(async move {
        let mut ns = 0u64;
        let end = Instant::now() + Duration::from_secs(4);
        let mut tick = tokio::time::interval(Duration::from_millis(10));
        while Instant::now() < end {
            tick.tick().await;
            ns += 10_000_000;
            for side in 0..2 {
                us[side]
                    .publish(Range {
                        header: header(ns, "us"),
                        radiation_type: Range::ULTRASOUND,
                        field_of_view: 0.5,
                        min_range: 0.02,
                        max_range: 4.0,
                        range: 2.0,
                        variance: 0.0,
                    })
                    .unwrap();
                colour[side]
                    .publish(ColourReading {
                        header: header(ns, "c"),
                        colour: ColorRGBA {
                            r: 0.9,
                            g: 0.1,
                            b: 0.1,
                            a: 1.0,
                        },
                        intensity: 0.3,
                        field_of_view: 3.0,
                        min_range: 0.0,
                        max_range: 6.0,
                    })
                    .unwrap();
            }
        }
    });
    // Let the brain start commanding, then flood.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let before = cmds.lock().unwrap().len();
    assert!(before > 0, "the brain commands before the flood");
    let flood_start = Instant::now();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(62);
    let mut sent = 0u64;
    while flood_start.elapsed() < Duration::from_secs(2) {
        // 10 kHz: 100 rewards per ms-ish batch of 10 ms.
        for _ in 0..100 {
            let _ = reward.publish(Reward {
                header: header(0, "x"),
                reward: 5.0,
                cause: Reward::TARGET_REACHED,
            });
            sent += 1;
        }
        for w in &raw {
            for g in garbage(&mut rng).into_iter().take(2) {
                let _ = w.write(g, None);
            }
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let flood_end = Instant::now();
    robot.await.unwrap();
    let during = cmds
        .lock()
        .unwrap()
        .iter()
        .filter(|t| **t >= flood_start && **t <= flood_end)
        .count();
    // 2 s at 100 Hz is 200 periods; the flood may cost a few, not most.
    assert!(
        during >= 100,
        "{during} commands during the flood of {sent} rewards"
    );
    let da = da.lock().unwrap().clone();
    assert!(!da.is_empty());
    assert!(
        da.iter().all(|d| (-1.0..=1.0).contains(d)),
        "dopamine left its bounds"
    );
    handle.shutdown();
    let summary = task.await.unwrap().unwrap();
    assert!(
        summary.dropped > 0,
        "garbage was dropped and counted: {summary:?}"
    );
}
