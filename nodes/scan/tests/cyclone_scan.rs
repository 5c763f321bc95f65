//! A LaserScan published from Cyclone DDS (PyPI `cyclonedds`, driven by
//! `scripts/ros2_inspect.py`) comes out of the node as the two ultrasonic
//! `Range` topics, read back by Cyclone: the nearest return of each sector,
//! REP-117's +inf where a sector sees nothing, the sector's frame and
//! width. Loopback only, its own domain.

use std::time::Duration;

use snn_nav_config::ScanParams;
use snn_nav_ros::{DdsScope, dds};
use snn_nav_scan_node::ScanNode;
use snn_nav_testkit::{Running, first_json as json, inspect, json_f64};

const DOMAIN: u16 = 191;
const LIMIT: Duration = Duration::from_secs(40);

fn echo_once(topic: &str) -> Running {
    Running::spawn(
        format!("echo {topic}"),
        inspect(
            DOMAIN,
            &["echo", topic, "--once", "--json", "--timeout", "30"],
        ),
        LIMIT,
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_cyclone_laser_scan_becomes_the_ultrasonic_pair() {
    let params = snn_nav_config::load::<ScanParams>(
        "/",
        "scan_to_range",
        &[],
        &["left.width:=0.3".into(), "right.width:=0.3".into()],
    )
    .unwrap();
    let ctx = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let node = ScanNode::new(&ctx, "/", "scan_to_range", vec![], params).unwrap();
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let task = tokio::spawn(node.run(async {
        let _ = stop_rx.await;
    }));

    let mut left = echo_once("/ultrasonic/left");
    let mut right = echo_once("/ultrasonic/right");
    // 21 rays from -1.0 rad in steps of 0.1: the left sector (0.4 ± 0.15)
    // holds the rays at 0.3, 0.4 and 0.5, the right one those at -0.5,
    // -0.4 and -0.3. Left: a return at 0.7 m, one at 0.05 (below
    // range_min: discarded) and one outside the sector nearer still; right:
    // nothing within range.
    let mut ranges = vec![".inf".to_owned(); 21];
    ranges[15] = "0.7".into(); // +0.5 rad
    ranges[14] = "0.05".into(); // +0.4 rad, below range_min
    ranges[18] = "0.2".into(); // +0.8 rad, outside the left sector
    ranges[6] = "9.0".into(); // -0.4 rad, beyond range_max
    let scan = format!(
        "{{header: {{frame_id: base_scan}}, angle_min: -1.0, angle_max: 1.0, \
         angle_increment: 0.1, range_min: 0.12, range_max: 3.5, ranges: [{}]}}",
        ranges.join(", ")
    );
    let mut publisher = Running::spawn(
        "pub /scan",
        inspect(
            DOMAIN,
            &[
                "pub",
                "/scan",
                "sensor_msgs/msg/LaserScan",
                &scan,
                "--rate",
                "10",
                "--times",
                "300",
            ],
        ),
        LIMIT,
    );

    let l = json(&mut left);
    let r = json(&mut right);
    publisher.kill();
    let _ = stop_tx.send(());
    let summary = task.await.unwrap().unwrap();

    assert!((json_f64(&l, "range") - 0.7).abs() < 1e-6, "{l}");
    assert_eq!(l["header"]["frame_id"], "ultrasonic_left");
    assert!((json_f64(&l, "field_of_view") - 0.3).abs() < 1e-6, "{l}");
    assert!((json_f64(&l, "min_range") - 0.12).abs() < 1e-6, "{l}");
    assert!((json_f64(&l, "max_range") - 3.5).abs() < 1e-6, "{l}");
    assert_eq!(json_f64(&l, "radiation_type"), 0.0, "ULTRASOUND");
    assert_eq!(json_f64(&r, "range"), f64::INFINITY, "{r}");
    assert_eq!(r["header"]["frame_id"], "ultrasonic_right");
    assert!(summary.scans > 0 && summary.dropped == 0, "{summary:?}");
}
