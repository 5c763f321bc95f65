//! The nodes' ROS 2 parameters over real DDS, from a ros2-client client
//! with rmw_fastrtps' request/reply mapping (`ServiceMapping::Enhanced`):
//! the six `rcl_interfaces` services of the real brain node,
//! `/parameter_events`, and `use_sim_time` honoured by the brain and the
//! reward node (their stamps follow `/clock`, not the wall clock).
//!
//! Loopback only; DDS domains 72, 74, 75 and 76, one per test.

mod common;

use std::sync::{Arc, Mutex};
use std::time::Duration;

use common::{client_node, context, wait_for};
use futures::StreamExt;
use ros2_client::parameters::raw;
use ros2_client::rcl_interfaces::{
    DescribeParametersRequest, DescribeParametersResponse, GetParameterTypesRequest,
    GetParameterTypesResponse, GetParametersRequest, GetParametersResponse, ListParametersRequest,
    ListParametersResponse, SetParametersAtomicallyResponse, SetParametersRequest,
    SetParametersResponse,
};
use ros2_client::{Client, Message, MessageTypeName, Name, ServiceMapping, ServiceTypeName};
use snn_nav_brain_node::BrainNode;
use snn_nav_config::decl::ParamValue;
use snn_nav_config::{BrainParams, RewardParams};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::msg::{ColourReading, Reward, SpikeCounts};
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{ColorRGBA, Header};
use snn_nav_reward_node::RewardNode;
use snn_nav_ros::params::{events_qos, wire};
use snn_nav_ros::{RosNode, qos};

fn client<Q, R>(node: &mut RosNode, service: &str, ty: &str) -> Client<Q, R>
where
    Q: Message + Clone + 'static,
    R: Message + 'static,
{
    client_of(node, "/brain", service, ty)
}

fn client_of<Q, R>(node: &mut RosNode, server: &str, service: &str, ty: &str) -> Client<Q, R>
where
    Q: Message + Clone + 'static,
    R: Message + 'static,
{
    node.inner_mut()
        .create_client(
            ServiceMapping::Enhanced,
            &Name::new(server, service).unwrap(),
            &ServiceTypeName::new("rcl_interfaces", ty),
            qos::reliable(),
            qos::reliable(),
        )
        .unwrap()
}

/// Calls until answered: a request sent before the server matched is
/// lost, so each try waits a second, for at most a minute in all.
async fn call<Q: Message + Clone + 'static, R: Message + 'static>(c: &Client<Q, R>, q: Q) -> R {
    for _ in 0..60 {
        if let Ok(Ok(r)) =
            tokio::time::timeout(Duration::from_secs(1), c.async_call_service(q.clone())).await
        {
            return r;
        }
    }
    panic!("no response from the service within a minute");
}

fn param(name: &str, v: &ParamValue) -> raw::Parameter {
    raw::Parameter {
        name: name.into(),
        value: wire::to_raw(Some(v)),
    }
}

fn value(v: &raw::ParameterValue) -> Option<ParamValue> {
    wire::from_raw(v).ok()
}

/// The brain loaded from its shipped parameters plus `overrides`, serving
/// its parameters.
fn brain(ctx: &ros2_client::Context, overrides: &[&str]) -> BrainNode {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let tree = snn_nav_config::load::tree::<BrainParams>("/", "brain", &[], &o).unwrap();
    let p = snn_nav_config::load::typed::<BrainParams>(&tree).unwrap();
    let (node, handle) = BrainNode::new(ctx, "/", "brain", vec![], p).unwrap();
    // The node runs until the test's runtime ends.
    std::mem::forget(handle);
    node.serve_parameters(tree).unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn brain_serves_the_six_parameter_services_and_announces_changes() {
    const DOMAIN: u16 = 72;
    let ctx = context(DOMAIN);
    let node = brain(&ctx, &["decoding.turn_gain:=21.5"]);
    let task = tokio::spawn(node.run());

    // A participant of its own: rustdds matches no reader with a writer of
    // the same participant.
    let client_ctx = context(DOMAIN);
    let mut me = client_node(&client_ctx, "/", "param_client");
    let events_sub = me
        .subscription::<raw::ParameterEvent>(
            "/parameter_events",
            MessageTypeName::new("rcl_interfaces", "ParameterEvent"),
            events_qos(),
        )
        .unwrap();
    let events = Arc::new(Mutex::new(Vec::new()));
    let e = events.clone();
    tokio::spawn(async move {
        let mut s = Box::pin(events_sub.async_stream());
        while let Some(Ok((m, _))) = s.next().await {
            e.lock().unwrap().push(m);
        }
    });
    let list: Client<ListParametersRequest, ListParametersResponse> =
        client(&mut me, "list_parameters", "ListParameters");
    let get: Client<GetParametersRequest, GetParametersResponse> =
        client(&mut me, "get_parameters", "GetParameters");
    let types: Client<GetParameterTypesRequest, GetParameterTypesResponse> =
        client(&mut me, "get_parameter_types", "GetParameterTypes");
    let describe: Client<DescribeParametersRequest, DescribeParametersResponse> =
        client(&mut me, "describe_parameters", "DescribeParameters");
    let set: Client<SetParametersRequest, SetParametersResponse> =
        client(&mut me, "set_parameters", "SetParameters");
    let atomic: Client<SetParametersRequest, SetParametersAtomicallyResponse> = client(
        &mut me,
        "set_parameters_atomically",
        "SetParametersAtomically",
    );

    // list: every leaf, `*` declarations as the keys present.
    let all = call(
        &list,
        ListParametersRequest {
            prefixes: vec![],
            depth: 0,
        },
    )
    .await
    .result;
    for n in [
        "use_sim_time",
        "phase",
        "decoding.turn_gain",
        "network.populations.motor.size",
        "network.projections.sensory_to_motor.w_max",
    ] {
        assert!(
            all.names.iter().any(|x| x == n),
            "{n} not listed: {:?}",
            all.names
        );
    }
    assert!(
        all.prefixes.iter().any(|p| p == "decoding"),
        "{:?}",
        all.prefixes
    );
    let decoding = call(
        &list,
        ListParametersRequest {
            prefixes: vec!["decoding".into()],
            // rclcpp counts the dot after the prefix as a level.
            depth: 2,
        },
    )
    .await
    .result;
    assert!(!decoding.names.is_empty());
    assert!(
        decoding.names.iter().all(|n| n.starts_with("decoding.")),
        "{:?}",
        decoding.names
    );

    // get: the effective values (the override included); unknown: not set.
    let got = call(
        &get,
        GetParametersRequest {
            names: vec![
                "decoding.turn_gain".into(),
                "phase".into(),
                "no.such".into(),
            ],
        },
    )
    .await
    .values;
    assert_eq!(value(&got[0]), Some(ParamValue::Double(21.5)));
    assert_eq!(value(&got[1]), Some(ParamValue::String("train".into())));
    assert_eq!(got[2].ptype, raw::ParameterType::NOT_SET);

    let t = call(
        &types,
        GetParameterTypesRequest {
            names: vec![
                "use_sim_time".into(),
                "seed".into(),
                "encoding.target.colour".into(),
                "x".into(),
            ],
        },
    )
    .await
    .values;
    assert_eq!(
        t,
        [
            raw::ParameterType::BOOL,
            raw::ParameterType::INTEGER,
            raw::ParameterType::DOUBLE_ARRAY,
            raw::ParameterType::NOT_SET
        ]
    );

    // describe: description with unit, ranges, constraints, access.
    let d = call(
        &describe,
        DescribeParametersRequest {
            names: vec![
                "decoding.smoothing".into(),
                "sensor_qos.depth".into(),
                "seed".into(),
                "decoding.turn_gain".into(),
            ],
        },
    )
    .await
    .values;
    assert!(d[0].description.contains("smoothing"), "{:?}", d[0]);
    let r = &d[0].floating_point_range[0];
    assert_eq!((r.from_value, r.to_value), (0.0, 1.0));
    assert_eq!(d[0].additional_constraints, "> 0");
    assert!(!d[0].read_only);
    assert_eq!(d[1].integer_range[0].from_value, 1);
    assert_eq!(d[1].integer_range[0].to_value, 10000);
    assert!(d[2].read_only);
    assert!(d[3].description.ends_with("(unit: rad/s)"), "{:?}", d[3]);

    // set: each on its own; accepted and refused side by side.
    let r = call(
        &set,
        SetParametersRequest {
            parameter: vec![
                param("decoding.turn_gain", &ParamValue::Integer(30)),
                param("seed", &ParamValue::Integer(2)),
                param("no.such", &ParamValue::Bool(true)),
                param("decoding.smoothing", &ParamValue::Double(1.5)),
                param("phase", &ParamValue::Integer(1)),
                param("decoding.stop_range", &ParamValue::Double(9.0)),
                param("phase", &ParamValue::String("test".into())),
            ],
        },
    )
    .await
    .results;
    let ok: Vec<bool> = r.iter().map(|x| x.successful).collect();
    assert_eq!(ok, [true, false, false, false, false, false, true], "{r:?}");
    for (i, why) in [
        (1, "read-only"),
        (2, "not a parameter"),
        (3, "outside [0, 1]"),
        (4, "is a string, not a integer"),
        (5, "slow_range"),
    ] {
        assert!(r[i].reason.contains(why), "{i}: {:?}", r[i]);
    }
    let got = call(
        &get,
        GetParametersRequest {
            names: vec!["decoding.turn_gain".into(), "seed".into(), "phase".into()],
        },
    )
    .await
    .values;
    assert_eq!(value(&got[0]), Some(ParamValue::Double(30.0)));
    assert_eq!(value(&got[1]), Some(ParamValue::Integer(1)));
    assert_eq!(value(&got[2]), Some(ParamValue::String("test".into())));

    // set atomically: one bad parameter refuses them all.
    let r = call(
        &atomic,
        SetParametersRequest {
            parameter: vec![
                param("decoding.base_speed", &ParamValue::Double(0.01)),
                param("decoding.max_angular", &ParamValue::Double(-1.0)),
            ],
        },
    )
    .await
    .result;
    assert!(!r.successful && r.reason.contains("max_angular"), "{r:?}");
    let r = call(
        &atomic,
        SetParametersRequest {
            parameter: vec![
                param("decoding.base_speed", &ParamValue::Double(0.02)),
                param("decoding.max_angular", &ParamValue::Double(2.0)),
            ],
        },
    )
    .await
    .result;
    assert!(r.successful, "{r:?}");
    let got = call(
        &get,
        GetParametersRequest {
            names: vec!["decoding.base_speed".into()],
        },
    )
    .await
    .values;
    assert_eq!(value(&got[0]), Some(ParamValue::Double(0.02)));

    // /parameter_events: the three accepted changes, from /brain.
    let ev = wait_for("three parameter events", Duration::from_secs(30), || {
        let e = events.lock().unwrap();
        (e.len() >= 3).then(|| e.clone())
    })
    .await;
    assert!(ev.iter().all(|e| e.node == "/brain"), "{ev:?}");
    let changed: Vec<Vec<String>> = ev
        .iter()
        .map(|e| {
            e.changed_parameters
                .iter()
                .map(|p| p.name.clone())
                .collect()
        })
        .collect();
    assert_eq!(
        changed,
        [
            vec!["decoding.turn_gain".to_owned()],
            vec!["phase".to_owned()],
            vec![
                "decoding.base_speed".to_owned(),
                "decoding.max_angular".to_owned()
            ],
        ]
    );
    assert_eq!(
        value(&ev[0].changed_parameters[0].value),
        Some(ParamValue::Double(30.0))
    );
    task.abort();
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

/// The simulated time to publish next (0: none yet) and every time
/// published so far.
type SimTime = Arc<Mutex<(u64, Vec<u64>)>>;

/// Publishes the four sensors (stamped 7 s, a time no clock shows) and
/// `/clock` every 10 ms (wall) until the runtime ends; the clock advances
/// 10 ms per message from where the test put it.
fn robot_and_clock(ctx: &ros2_client::Context, clock_ns: SimTime) {
    let mut n = client_node(ctx, "/", "fake_robot");
    let s = qos::sensor_data();
    let us: [snn_nav_ros::Pub<Range>; 2] = ["ultrasonic/left", "ultrasonic/right"]
        .map(|t| n.publisher(t, Range::type_name(), s.clone()).unwrap());
    let colour: [snn_nav_ros::Pub<ColourReading>; 2] = ["colour/left", "colour/right"].map(|t| {
        n.publisher(t, ColourReading::type_name(), s.clone())
            .unwrap()
    });
    let clock: snn_nav_ros::Pub<Clock> = n
        .publisher("/clock", Clock::type_name(), qos::clock())
        .unwrap();
    tokio::spawn(async move {
        let _node = n;
        let stamp = 7_000_000_000;
        loop {
            for p in &us {
                let _ = p.publish(Range {
                    header: header(stamp, "us"),
                    radiation_type: Range::ULTRASOUND,
                    field_of_view: 0.52,
                    min_range: 0.02,
                    max_range: 4.0,
                    range: f32::INFINITY,
                    variance: 0.0,
                });
            }
            for p in &colour {
                let _ = p.publish(ColourReading {
                    header: header(stamp, "colour"),
                    colour: ColorRGBA::default(),
                    intensity: 0.0,
                    field_of_view: 3.0,
                    min_range: 0.0,
                    max_range: 6.0,
                });
            }
            let t = {
                let mut c = clock_ns.lock().unwrap();
                let t = c.0;
                if t > 0 {
                    c.1.push(t);
                    c.0 += 10_000_000;
                }
                t
            };
            if t > 0 {
                let _ = clock.publish(Clock {
                    clock: header(t, "").stamp,
                });
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    });
}

/// The stamps (ns) of what `topic` carries, as they arrive.
fn stamps<T>(
    node: &mut RosNode,
    topic: &str,
    qos: ros2_client::QosProfile,
    stamp: fn(&T) -> &Time,
) -> Arc<Mutex<Vec<u64>>>
where
    T: RosMessage + serde::de::DeserializeOwned + Send + Sync + 'static,
{
    let sub = node.subscription::<T>(topic, T::type_name(), qos).unwrap();
    let got = Arc::new(Mutex::new(Vec::new()));
    let g = got.clone();
    tokio::spawn(async move {
        let mut s = Box::pin(sub.async_stream());
        while let Some(Ok((m, _))) = s.next().await {
            let t = stamp(&m);
            g.lock()
                .unwrap()
                .push(t.sec as u64 * 1_000_000_000 + u64::from(t.nanosec));
        }
    });
    got
}

/// Runs `/clock` from 100 s, then jumps it to 250.5 s: what `got` receives
/// is stamped with times the clock showed only (never the wall clock,
/// never the sensors' 7 s), and follows the jump.
async fn stamps_follow_the_clock(clock: &SimTime, got: &Arc<Mutex<Vec<u64>>>) {
    for t in [100_000_000_000u64, 250_500_000_000] {
        clock.lock().unwrap().0 = t;
        wait_for(
            &format!("a message stamped at or after {t} ns"),
            Duration::from_secs(30),
            || got.lock().unwrap().iter().any(|&s| s >= t).then_some(()),
        )
        .await;
    }
    let published = clock.lock().unwrap().1.clone();
    let g = got.lock().unwrap().clone();
    assert!(
        g.iter().all(|t| published.contains(t)),
        "stamps not from /clock: {g:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn brain_with_use_sim_time_stamps_and_ticks_on_clock() {
    const DOMAIN: u16 = 74;
    let ctx = context(DOMAIN);
    let node = brain(&ctx, &["time_mode:=realtime", "use_sim_time:=true"]);
    let task = tokio::spawn(node.run());
    // Participants of their own: rustdds matches no reader with a writer
    // of the same participant.
    let (watcher_ctx, robot_ctx) = (context(DOMAIN), context(DOMAIN));
    let mut me = client_node(&watcher_ctx, "/", "watcher");
    let got = stamps::<SpikeCounts>(&mut me, "/brain/spike_counts", qos::sensor_data(), |m| {
        &m.header.stamp
    });
    let clock: SimTime = Arc::default();
    robot_and_clock(&robot_ctx, clock.clone());
    stamps_follow_the_clock(&clock, &got).await;
    task.abort();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn reward_node_with_use_sim_time_stamps_and_ticks_on_clock() {
    const DOMAIN: u16 = 75;
    let ctx = context(DOMAIN);
    let o = [
        "time_mode:=realtime".to_owned(),
        "use_sim_time:=true".to_owned(),
    ];
    let tree = snn_nav_config::load::tree::<RewardParams>("/", "reward", &[], &o).unwrap();
    let p = snn_nav_config::load::typed::<RewardParams>(&tree).unwrap();
    let node = RewardNode::new(&ctx, "/", "reward", vec![], p)
        .unwrap()
        .serve_parameters(tree)
        .unwrap();
    let task = tokio::spawn(node.run(std::future::pending()));
    let (watcher_ctx, robot_ctx) = (context(DOMAIN), context(DOMAIN));
    let mut me = client_node(&watcher_ctx, "/", "watcher");
    let got = stamps::<Reward>(&mut me, "reward", qos::reliable(), |m| &m.header.stamp);
    let clock: SimTime = Arc::default();
    robot_and_clock(&robot_ctx, clock.clone());
    stamps_follow_the_clock(&clock, &got).await;
    task.abort();
}

/// The simulator in a namespace: its services live under its fully
/// qualified name, `realtime_factor` (its one dynamic parameter) is
/// accepted within its rules and refused outside them.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn simulator_serves_its_parameters_under_its_namespace() {
    use snn_nav_config::SimulatorParams;
    use snn_nav_simulator_node::{Control, SimulatorNode};

    const DOMAIN: u16 = 76;
    let ctx = context(DOMAIN);
    let o = ["time_mode:=realtime".to_owned()];
    let tree =
        snn_nav_config::load::tree::<SimulatorParams>("/robot1", "simulator", &[], &o).unwrap();
    let p = snn_nav_config::load::typed::<SimulatorParams>(&tree).unwrap();
    let (node, handle) = SimulatorNode::new(&ctx, "/robot1", "simulator", vec![], p).unwrap();
    let task = tokio::spawn(node.serve_parameters(tree).unwrap().run());

    let client_ctx = context(DOMAIN);
    let mut me = client_node(&client_ctx, "/", "param_client");
    let set: Client<SetParametersRequest, SetParametersResponse> = client_of(
        &mut me,
        "/robot1/simulator",
        "set_parameters",
        "SetParameters",
    );
    let get: Client<GetParametersRequest, GetParametersResponse> = client_of(
        &mut me,
        "/robot1/simulator",
        "get_parameters",
        "GetParameters",
    );
    let r = call(
        &set,
        SetParametersRequest {
            parameter: vec![
                param("realtime_factor", &ParamValue::Double(4.0)),
                param("realtime_factor", &ParamValue::Double(-1.0)),
                param("use_sim_time", &ParamValue::Bool(true)),
            ],
        },
    )
    .await
    .results;
    assert!(r[0].successful, "{r:?}");
    assert!(
        !r[1].successful && r[1].reason.contains("realtime_factor"),
        "{r:?}"
    );
    assert!(
        !r[2].successful && r[2].reason.contains("read-only"),
        "{r:?}"
    );
    let got = call(
        &get,
        GetParametersRequest {
            names: vec!["realtime_factor".into(), "use_sim_time".into()],
        },
    )
    .await
    .values;
    assert_eq!(value(&got[0]), Some(ParamValue::Double(4.0)));
    assert_eq!(value(&got[1]), Some(ParamValue::Bool(false)));
    handle.send(Control::Shutdown);
    task.await.unwrap().unwrap();
}
