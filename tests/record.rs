//! `snn-nav run --record`: a short run over DDS writes an MCAP file that an
//! independent reader (PyPI's `mcap` + `mcap-ros2-support`, via
//! scripts/mcap_check.py) opens: every topic present with its ROS type's
//! `ros2msg` schema and CDR messages that decode, counted as the nodes
//! published them, log times monotonic. A file cut short still reads up to
//! its last whole chunk, and the recording gives back the results the
//! launcher heard, which `snn-nav figures --from RUN.mcap` draws. Nodes run
//! by hand with `-p record:=FILE` each record what they publish, and
//! `snn-nav record` records nodes in other processes over DDS.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use serde_json::Value;
use snn_nav_config::Configs;
use snn_nav_launcher::dds;

/// This file's DDS domain (see the list of used domains in the README).
const DOMAIN: u16 = 180;

const OVERRIDES: [&str; 5] = [
    "launcher:protocol.train.sim_seconds:=20.0",
    "launcher:protocol.test.episodes:=2",
    "launcher:protocol.test.timeout:=5.0",
    "launcher:protocol.record.raster_seconds:=0.5",
    "launcher:seed:=3",
];

fn check(path: &Path, stream: bool) -> Value {
    let mut cmd = Command::new(snn_nav_testkit::python());
    cmd.arg(snn_nav_testkit::repo_root().join("scripts/mcap_check.py"));
    if stream {
        cmd.arg("--stream");
    }
    let out = cmd.arg(path).output().expect("running mcap_check.py");
    assert!(
        out.status.success(),
        "mcap_check.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("mcap_check.py prints JSON")
}

/// The topics a Foxglove layout refers to: plot paths (`/topic.field`),
/// image topics and the 3D panel's topic keys.
fn layout_topics(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if k == "topics" {
                    if let Value::Object(t) = x {
                        out.extend(t.keys().cloned());
                    }
                } else if let (Some(s), true) = (x.as_str(), k == "value" || k == "imageTopic") {
                    out.push(s.split('.').next().unwrap_or(s).to_owned());
                } else {
                    layout_topics(x, out);
                }
            }
        }
        Value::Array(a) => a.iter().for_each(|x| layout_topics(x, out)),
        _ => {}
    }
}

fn count(v: &Value, topic: &str) -> u64 {
    v["topics"][topic]["count"].as_u64().unwrap_or(0)
}

#[test]
fn a_recorded_run_reads_back_with_an_independent_reader() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let overrides: Vec<String> = OVERRIDES.iter().map(|s| s.to_string()).collect();
    let c = Configs::load(&[], &overrides).unwrap();
    let opts = dds::RunOptions {
        record: Some(path.clone()),
        live: None,
    };
    let (result, _) =
        dds::run_dds_blocking_with(&c, &dds::Placement::loopback(DOMAIN), true, &opts).unwrap();

    let v = check(&path, false);
    assert!(v["error"].is_null(), "{}", v["error"]);
    let expected: BTreeMap<&str, &str> = [
        ("/ultrasonic/left", "sensor_msgs/msg/Range"),
        ("/ultrasonic/right", "sensor_msgs/msg/Range"),
        ("/colour/left", "snn_nav_msgs/msg/ColourReading"),
        ("/colour/right", "snn_nav_msgs/msg/ColourReading"),
        ("/odom", "nav_msgs/msg/Odometry"),
        ("/clock", "rosgraph_msgs/msg/Clock"),
        ("/reward", "snn_nav_msgs/msg/Reward"),
        ("/episode", "snn_nav_msgs/msg/EpisodeEvent"),
        ("/cmd_vel", "geometry_msgs/msg/Twist"),
        ("/brain/dopamine", "std_msgs/msg/Float32"),
        ("/brain/spike_counts", "snn_nav_msgs/msg/SpikeCounts"),
        ("/brain/group_weights", "snn_nav_msgs/msg/GroupWeights"),
        ("/tf", "tf2_msgs/msg/TFMessage"),
        ("/arena", "visualization_msgs/msg/MarkerArray"),
        ("/path", "visualization_msgs/msg/Marker"),
    ]
    .into();
    let summary = v["summary_counts"].as_object().expect("a summary section");
    for (topic, ty) in &expected {
        let t = &v["topics"][topic];
        assert_eq!(t["schema"], *ty, "{topic}: {t}");
        assert_eq!(t["schema_encoding"], "ros2msg", "{topic}");
        assert_eq!(t["message_encoding"], "cdr", "{topic}");
        assert_eq!(t["monotonic"], true, "{topic}: log times go back");
        // Every message the summary counts decoded.
        assert!(count(&v, topic) > 0, "{topic}: no messages");
        assert_eq!(summary[*topic].as_u64(), Some(count(&v, topic)), "{topic}");
    }

    // Counted as published: the simulator publishes the sensors, odometry,
    // clock and reward once per frame (a frame the lockstep re-sent, twice),
    // the brain a command, its dopamine and spike counts once per frame it
    // answers (lockstep: all of them), stamped (or logged) at the frame's
    // time: every frame's time is on every per-frame topic.
    let frames = count(&v, "/odom");
    let distinct = |t: &str| v["topics"][t]["distinct_log_times"].as_u64().unwrap_or(0);
    let sent = [
        "/ultrasonic/left",
        "/ultrasonic/right",
        "/colour/left",
        "/colour/right",
        "/clock",
        "/reward",
        "/tf",
    ];
    let counts: Vec<(&str, u64)> = sent.iter().map(|t| (*t, count(&v, t))).collect();
    assert!(
        counts.iter().all(|(_, n)| *n == frames),
        "{frames} odometry messages, but {counts:?}"
    );
    let answered = ["/cmd_vel", "/brain/dopamine", "/brain/spike_counts"];
    let times: Vec<(&str, u64)> = sent
        .iter()
        .chain(&answered)
        .map(|t| (*t, distinct(t)))
        .collect();
    let frames = distinct("/odom");
    assert!(
        times.iter().all(|(_, n)| *n == frames),
        "{frames} frame times, but {times:?}"
    );
    // 20 s of training and two testing episodes of at most 5 s, 10 ms each.
    assert!((2_000..=3_100).contains(&frames), "{frames} frames");
    // The episode events are the ones the launcher heard, in order.
    let heard = result.train.episodes.len() + result.test.episodes.len();
    let events = &v["topics"]["/episode"]["values"];
    let ends = events
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e[0] != 0)
        .count();
    assert_eq!(ends, heard, "{events}");
    let weights = result.train.weights.len() + result.test.weights.len();
    assert!(count(&v, "/brain/group_weights") >= weights as u64);
    assert!(
        v["topics"]["/brain/group_weights"]["values"]
            .as_array()
            .unwrap()
            .iter()
            .all(|n| n == 8)
    );
    // The view: the pose as odom -> base_link, the arena's obstacles.
    assert_eq!(v["topics"]["/tf"]["values"][0][0], "odom");
    assert_eq!(v["topics"]["/tf"]["values"][0][1], "base_link");
    let arena = &v["topics"]["/arena"]["values"][0];
    for ns in ["obstacles", "target", "walls"] {
        assert!(arena.as_array().unwrap().iter().any(|n| n == ns), "{arena}");
    }
    // The live raster: a mono8 image a second, a row per neuron and a
    // column per 10 ms period, with spikes in it.
    let rasters = v["topics"]["/brain/spike_raster"]["values"]
        .as_array()
        .expect("a raster channel")
        .clone();
    assert!(rasters.len() >= 20, "{} raster images", rasters.len());
    for r in &rasters {
        let (h, w) = (r[0].as_u64().unwrap(), r[1].as_u64().unwrap());
        assert_eq!(
            (w, &r[2], r[3].as_u64().unwrap()),
            (100, &Value::from("mono8"), 100)
        );
        assert!(h >= 6, "{r}");
        assert_eq!(r[4].as_u64().unwrap(), h * w, "{r}");
    }
    assert!(
        rasters.iter().all(|r| r[5].as_u64().unwrap() > 0),
        "{rasters:?}"
    );
    // Every topic the shipped Foxglove layout shows is in the recording.
    let layout: Value = serde_json::from_str(
        &std::fs::read_to_string(snn_nav_testkit::repo_root().join("docs/foxglove-layout.json"))
            .unwrap(),
    )
    .unwrap();
    let mut shown = Vec::new();
    layout_topics(&layout, &mut shown);
    assert!(shown.len() >= 6, "{shown:?}");
    for t in &shown {
        assert!(
            !v["topics"][t.as_str()].is_null(),
            "the layout shows {t}, not recorded"
        );
    }

    // The recording gives back what the launcher heard.
    let period_ns = (c.sim.control_period * 1e9).round() as u64;
    let every = c.launcher.protocol.record.trajectory_every;
    let back = snn_nav_record::replay(&path, every, period_ns).unwrap();
    assert!(back.truncated.is_none(), "{:?}", back.truncated);
    for (phase, a, b) in [
        ("train", &result.train, &back.result.train),
        ("test", &result.test, &back.result.test),
    ] {
        assert_eq!(a.episodes, b.episodes, "{phase}: episodes");
        assert_eq!(a.weights, b.weights, "{phase}: weights");
    }

    // Cut short (as by a kill, mid-chunk): both readers read what is whole.
    let bytes = std::fs::read(&path).unwrap();
    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 3 / 5]).unwrap();
    let w = check(&cut, true);
    assert!(!w["error"].is_null(), "a cut file ends in an error");
    let got = count(&w, "/odom");
    assert!(got > frames / 4 && got < frames, "{got} of {frames}");
    let part = snn_nav_record::replay(&cut, every, period_ns).unwrap();
    assert!(part.truncated.is_some());
    assert!(part.counts["/odom"] as u64 >= got);

    // `snn-nav figures --from RUN.mcap` draws them.
    let figs = dir.path().join("figs");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    cmd.args(["figures", "--from"])
        .arg(&path)
        .arg("--out")
        .arg(&figs);
    for o in OVERRIDES {
        cmd.args(["-p", o]);
    }
    let out = cmd.output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // (Rasters and the first-reward change are not on the topics; the
    // success-rate figure needs a completed training episode.)
    for f in [
        "weights.png",
        "trajectories_train.png",
        "trajectories_test.png",
    ] {
        assert!(figs.join(f).exists(), "{f} not drawn: {text}");
    }
}

/// The live view: a WebSocket client speaking the Foxglove protocol
/// connects while the run starts, subscribes to two channels and receives
/// their messages (decodable CDR) while the robot trains.
#[test]
fn the_live_view_streams_subscribed_channels_while_the_run_trains() {
    use futures::{SinkExt, StreamExt};
    use tokio_tungstenite::tungstenite::{Message, client::IntoClientRequest};

    // A free loopback port (bound and released; the server binds it again).
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr: std::net::SocketAddr = ([127, 0, 0, 1], port).into();
    let overrides = [
        "launcher:protocol.train.sim_seconds:=60.0".to_string(),
        "launcher:protocol.test.episodes:=1".into(),
        "launcher:protocol.test.timeout:=5.0".into(),
        "launcher:seed:=4".into(),
    ];
    let c = Configs::load(&[], &overrides).unwrap();
    let run = std::thread::spawn(move || {
        let opts = dds::RunOptions {
            record: None,
            live: Some(addr),
        };
        dds::run_dds_blocking_with(&c, &dds::Placement::loopback(DOMAIN + 1), true, &opts)
            .map(|(result, _)| result)
    });
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let (odom, weights) = rt.block_on(async move {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
        let mut ws = loop {
            let mut req = format!("ws://{addr}").into_client_request().unwrap();
            req.headers_mut().insert(
                "sec-websocket-protocol",
                "foxglove.websocket.v1".parse().unwrap(),
            );
            match tokio_tungstenite::connect_async(req).await {
                Ok((ws, resp)) => {
                    assert_eq!(
                        resp.headers()["sec-websocket-protocol"],
                        "foxglove.websocket.v1"
                    );
                    break ws;
                }
                Err(_) if std::time::Instant::now() < deadline => {
                    tokio::time::sleep(std::time::Duration::from_millis(5)).await;
                }
                Err(e) => panic!("no live view at {addr}: {e}"),
            }
        };
        let mut channels: BTreeMap<String, (u64, String)> = BTreeMap::new();
        while channels.is_empty() {
            let Some(Ok(Message::Text(t))) = ws.next().await else {
                panic!("the server closed before advertising");
            };
            let v: Value = serde_json::from_str(&t).unwrap();
            if v["op"] == "advertise" {
                for ch in v["channels"].as_array().unwrap() {
                    assert_eq!(ch["encoding"], "cdr");
                    assert_eq!(ch["schemaEncoding"], "ros2msg");
                    channels.insert(
                        ch["topic"].as_str().unwrap().into(),
                        (
                            ch["id"].as_u64().unwrap(),
                            ch["schemaName"].as_str().unwrap().into(),
                        ),
                    );
                }
            }
        }
        assert_eq!(channels["/odom"].1, "nav_msgs/msg/Odometry");
        assert_eq!(
            channels["/brain/group_weights"].1,
            "snn_nav_msgs/msg/GroupWeights"
        );
        let sub = serde_json::json!({"op": "subscribe", "subscriptions": [
            {"id": 7, "channelId": channels["/odom"].0},
            {"id": 9, "channelId": channels["/brain/group_weights"].0},
        ]});
        ws.send(Message::text(sub.to_string())).await.unwrap();
        let (mut odom, mut weights) = (Vec::new(), 0);
        while let Some(Ok(m)) = ws.next().await {
            let Message::Binary(b) = m else { continue };
            assert_eq!(b[0], 0x01, "messageData opcode");
            let id = u32::from_le_bytes(b[1..5].try_into().unwrap());
            let t = u64::from_le_bytes(b[5..13].try_into().unwrap());
            match id {
                7 => {
                    let o: snn_nav_msgs::nav_msgs::Odometry =
                        snn_nav_msgs::from_cdr(&b[13..]).unwrap();
                    assert_eq!(snn_nav_wire::time::stamp_ns(&o.header), t);
                    odom.push(t);
                }
                9 => {
                    let w: snn_nav_msgs::msg::GroupWeights =
                        snn_nav_msgs::from_cdr(&b[13..]).unwrap();
                    assert_eq!(w.mean_weight.len(), 8);
                    weights += 1;
                }
                _ => panic!("subscription id {id} was never asked for"),
            }
            if odom.len() >= 5 && weights >= 2 {
                break;
            }
        }
        (odom, weights)
    });
    assert!(
        odom.len() >= 5 && weights >= 2,
        "{} odometry, {weights} weights",
        odom.len()
    );
    // Non-decreasing: a frame the lockstep re-sent has its first's stamp.
    assert!(odom.windows(2).all(|w| w[0] <= w[1]), "{odom:?}");
    run.join().unwrap().unwrap();
}

/// A node run by hand in lockstep with `-p record:=FILE`.
fn recording_node(which: &str, domain: u16, file: &Path, params: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    c.args(["node", which, "--ros-args", "-p"])
        .arg(format!("record:={}", file.display()))
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("RUST_LOG")
        .env_remove("SNN_NAV_DDS_INTERFACES")
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    for p in params {
        c.args(["-p", p]);
    }
    c
}

#[test]
fn nodes_run_by_hand_record_what_they_publish() {
    let dir = tempfile::tempdir().unwrap();
    let (sim_file, brain_file) = (dir.path().join("sim.mcap"), dir.path().join("brain.mcap"));
    let domain = 192;
    let sim = recording_node(
        "simulator",
        domain,
        &sim_file,
        &["episodes.count:=2", "world.episode.timeout:=5.0"],
    );
    let brain = recording_node("brain", domain, &brain_file, &["require_reward:=false"]);
    let long = std::time::Duration::from_secs(120);
    let mut sim = snn_nav_testkit::Running::spawn("simulator", sim, long);
    let mut brain = snn_nav_testkit::Running::spawn("brain", brain, long);
    let out = sim.wait().clone();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}\n{err}", out.status);
    assert!(
        err.contains("recorded ") && err.contains("sim.mcap"),
        "{err}"
    );
    // SIGINT, as a user's Ctrl-C: the brain closes its file before it exits.
    let int = Command::new("kill")
        .args(["-INT", &brain.id().to_string()])
        .status()
        .unwrap();
    assert!(int.success());
    let out = brain.wait().clone();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("recorded ") && err.contains("brain.mcap"),
        "{err}"
    );

    // The simulator's file: its own topics and the view, nothing of the
    // brain's.
    let s = check(&sim_file, false);
    assert!(s["error"].is_null(), "{}", s["error"]);
    let frames = s["topics"]["/odom"]["distinct_log_times"].as_u64().unwrap();
    assert!((100..=1_100).contains(&frames), "{frames} frames");
    for t in [
        "/ultrasonic/left",
        "/ultrasonic/right",
        "/colour/left",
        "/colour/right",
        "/clock",
        "/reward",
        "/tf",
    ] {
        assert_eq!(count(&s, t), count(&s, "/odom"), "{t}");
    }
    for t in ["/episode", "/arena", "/path"] {
        assert!(count(&s, t) > 0, "{t}: {s}");
    }
    assert!(s["topics"]["/cmd_vel"].is_null(), "{s}");
    // The brain's file: its command, dopamine, spike counts (one per frame
    // it answered) and weights, and no sensor.
    let b = check(&brain_file, false);
    assert!(b["error"].is_null(), "{}", b["error"]);
    let answered = b["topics"]["/brain/spike_counts"]["distinct_log_times"]
        .as_u64()
        .unwrap();
    assert!(
        answered + 1 >= frames && answered <= frames,
        "{answered} of {frames}"
    );
    for (t, ty) in [
        ("/cmd_vel", "geometry_msgs/msg/Twist"),
        ("/brain/dopamine", "std_msgs/msg/Float32"),
        ("/brain/spike_counts", "snn_nav_msgs/msg/SpikeCounts"),
        ("/brain/group_weights", "snn_nav_msgs/msg/GroupWeights"),
    ] {
        assert_eq!(b["topics"][t]["schema"], ty, "{t}");
        assert_eq!(b["topics"][t]["monotonic"], true, "{t}");
        assert!(count(&b, t) > 0, "{t}");
    }
    assert!(b["topics"]["/odom"].is_null(), "{b}");
}

#[test]
fn the_launcher_refuses_a_node_record_parameter() {
    let mut o: Vec<String> = OVERRIDES.iter().map(|s| s.to_string()).collect();
    o.push("brain:record:=x.mcap".into());
    let c = Configs::load(&[], &o).unwrap();
    let e = dds::run_dds_blocking_with(
        &c,
        &dds::Placement::loopback(DOMAIN),
        true,
        &dds::RunOptions::default(),
    )
    .map(|_| ())
    .unwrap_err();
    let e = format!("{e:#}");
    assert!(
        e.contains("brain:record:=x.mcap") && e.contains("--record"),
        "{e}"
    );
}

#[test]
fn snn_nav_record_subscribes_to_nodes_in_other_processes() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("hand.mcap");
    let domain = 193;
    // The recorder first (it subscribes), then a simulator alone in real
    // time: its sensors, odometry, clock and episodes come over DDS.
    let mut rec = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    rec.arg("record")
        .arg(&file)
        .args(["--domain", &domain.to_string(), "--duration", "15"])
        .env_remove("RUST_LOG")
        .env_remove("SNN_NAV_DDS_INTERFACES")
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let long = std::time::Duration::from_secs(60);
    let mut rec = snn_nav_testkit::Running::spawn("snn-nav record", rec, long);
    let mut sim = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    sim.args(["node", "simulator", "--ros-args"])
        .args(["-p", "time_mode:=realtime", "-p", "realtime_factor:=5.0"])
        .args([
            "-p",
            "episodes.count:=3",
            "-p",
            "world.episode.timeout:=4.0",
        ])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("RUST_LOG")
        .env_remove("SNN_NAV_DDS_INTERFACES")
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let mut sim = snn_nav_testkit::Running::spawn("simulator", sim, long);
    let out = sim.wait().clone();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = rec.wait().clone();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}\n{err}", out.status);

    let v = check(&file, false);
    assert!(v["error"].is_null(), "{}", v["error"]);
    // Best effort over DDS: the first frames may come before discovery.
    let frames = count(&v, "/odom");
    assert!(frames >= 500, "{frames} odometry messages: {v}");
    for t in ["/ultrasonic/left", "/colour/right", "/clock", "/tf"] {
        assert!(
            count(&v, t) + 50 >= frames,
            "{t}: {} of {frames}",
            count(&v, t)
        );
    }
    assert!(count(&v, "/episode") >= 2, "{v}");
    assert!(count(&v, "/arena") >= 1, "{v}");
}

#[test]
fn moving_obstacles_move_in_the_recorded_arena() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("moving.mcap");
    let mut o: Vec<String> = OVERRIDES.iter().map(|s| s.to_string()).collect();
    o[0] = "launcher:protocol.train.sim_seconds:=10.0".into();
    o.push("simulator:world.obstacles.speed:=0.1".into());
    let c = Configs::load(&[], &o).unwrap();
    let opts = dds::RunOptions {
        record: Some(path.clone()),
        live: None,
    };
    let (result, _) =
        dds::run_dds_blocking_with(&c, &dds::Placement::loopback(194), true, &opts).unwrap();
    let v = check(&path, false);
    assert!(v["error"].is_null(), "{}", v["error"]);
    // Every 0.1 s of each episode the obstacles where the simulator has
    // them (replayed from the scenario: their motion does not depend on
    // the robot), besides the arena at each start.
    let episodes = (result.train.episodes.len() + result.test.episodes.len()) as u64;
    let arena = count(&v, "/arena");
    assert!(
        arena > 50 + episodes,
        "{arena} arena messages, {episodes} episodes"
    );
    let track: Vec<(f64, f64)> = v["topics"]["/arena"]["obstacle0"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let half = 0.5 * c.sim.world.arena.size_x;
    assert!(
        track.iter().all(|(x, y)| x.abs() < half && y.abs() < half),
        "{track:?}"
    );
    let moved = track.windows(2).filter(|w| w[0] != w[1]).count();
    assert!(
        moved * 2 > track.len(),
        "obstacle 0 still in most messages: {track:?}"
    );
    // At 0.1 m/s, a step of 0.1 s moves it by 1 cm (or it bounced).
    let step = track
        .windows(2)
        .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
        .filter(|d| *d < 0.05)
        .fold(0.0f64, f64::max);
    assert!(
        (0.009..=0.0111).contains(&step),
        "largest 0.1 s step {step} m"
    );
}
