//! Helpers shared by the DDS integration tests: loopback contexts, bounded
//! waits, hand-built scenarios.
#![allow(dead_code)]

pub mod fastdds_peer;

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::{Context, NodeOptions};
use snn_nav_ros::{DdsScope, RosNode, dds};
use snn_nav_world::{Obstacle, Pose2, Rgba, Scenario, ScenarioSet, Target};

/// A loopback context on `domain` (each test file picks its own domains so
/// that parallel tests never hear each other).
pub fn context(domain: u16) -> Context {
    dds::context(domain, &DdsScope::Loopback).expect("loopback DDS participant")
}

/// A plain node for a test client.
pub fn client_node(ctx: &Context, ns: &str, name: &str) -> RosNode {
    RosNode::new(ctx, ns, name, vec![], NodeOptions::new()).expect("test client node")
}

/// Every message `sub` delivers from now on, in arrival order (messages
/// that fail to decode are skipped), gathered by a task of its own.
pub fn collect<T>(sub: ros2_client::Subscription<T>) -> Arc<Mutex<Vec<T>>>
where
    T: serde::de::DeserializeOwned + Send + Sync + 'static,
{
    use futures::StreamExt;
    let got = Arc::new(Mutex::new(Vec::new()));
    let g = got.clone();
    tokio::spawn(async move {
        let mut s = Box::pin(sub.async_stream());
        while let Some(r) = s.next().await {
            if let Ok((m, _)) = r {
                g.lock().unwrap().push(m);
            }
        }
    });
    got
}

/// The network's group mean weights by (pre, post) group name.
pub fn group_means(net: &snn_nav_spiking::Network) -> HashMap<(String, String), f64> {
    let name = |g| net.group_info(g).unwrap().name.clone();
    net.group_mean_weights()
        .into_iter()
        .map(|w| ((name(w.pre), name(w.post)), w.mean))
        .collect()
}

/// Polls `f` every 5 ms until it returns `Some`, or panics after `limit`
/// naming `what`.
pub async fn wait_for<T>(what: &str, limit: Duration, mut f: impl FnMut() -> Option<T>) -> T {
    let end = Instant::now() + limit;
    loop {
        if let Some(v) = f() {
            return v;
        }
        assert!(
            Instant::now() < end,
            "timed out after {limit:?} waiting for {what}"
        );
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

pub const RED: Rgba = Rgba {
    r: 0.9,
    g: 0.1,
    b: 0.1,
    a: 1.0,
};
pub const BLUE: Rgba = Rgba {
    r: 0.1,
    g: 0.3,
    b: 0.9,
    a: 1.0,
};

/// A robot at (-1.5, 0) heading +x toward a 0.4 m box centred at (0.5, 0);
/// the target is off the path, at (-1.5, 1.5).
pub fn corridor_scenario() -> Scenario {
    Scenario {
        seed: None,
        obstacles: vec![Obstacle::fixed([0.5, 0.0], [0.2, 0.2], 0.0, BLUE)],
        target: Target {
            position: [-1.5, 1.5],
            radius: 0.1,
            colour: RED,
        },
        start: Pose2 {
            x: -1.5,
            y: 0.0,
            theta: 0.0,
        },
    }
}

/// Writes scenarios to a JSON file in `dir` and returns its path.
pub fn write_scenarios(dir: &std::path::Path, scenarios: Vec<Scenario>) -> String {
    let path = dir.join("scenarios.json");
    std::fs::write(&path, ScenarioSet { scenarios }.to_json()).unwrap();
    path.to_string_lossy().into_owned()
}
