//! `/rosout` keeps a bounded history while nobody listens: a node logs far
//! more than the depth with no reader, then a late transient-local reader
//! joins and receives at most the depth, the newest records.
//!
//! One test per binary: it installs this process's global logger.

use std::time::{Duration, Instant};

use ros2_client::NodeOptions;
use ros2_client::qos::History;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::rcl_interfaces::Log;
use snn_nav_ros::logging::{self, Console, LogConfig, LogLevels};
use snn_nav_ros::{DdsScope, RosNode, dds, rosout};

const DOMAIN: u16 = 171;

fn wait_for(what: &str, limit: Duration, f: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !f() {
        assert!(
            t0.elapsed() < limit,
            "timed out waiting for {what}: {:?}",
            rosout::stats()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_late_joiner_gets_at_most_the_depth() {
    assert!(logging::init_with(LogConfig {
        namespace: "/".into(),
        name: "flood".into(),
        levels: LogLevels::default(),
        rust_log: None,
        console: Console::Discard,
        rosout: true,
    }));
    let ctx = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let _node = RosNode::new(&ctx, "/", "flood", vec![], NodeOptions::new()).unwrap();

    // A burst, then records at the publishing rate for longer than rustdds'
    // 6-s history clean-up, so that far more than DEPTH are written.
    let t0 = Instant::now();
    let mut i = 0u64;
    while t0.elapsed() < Duration::from_secs(9) {
        let due = rosout::DEPTH as f64 + t0.elapsed().as_secs_f64() * rosout::RATE;
        while (i as f64) < due {
            tracing::info!(target: "snn_nav_flood", i, "record");
            i += 1;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    // And a flood far beyond the queue and the rate: dropped, not blocking.
    let flood = Instant::now();
    for _ in 0..20_000 {
        tracing::info!(target: "snn_nav_flood", i, "record");
        i += 1;
    }
    assert!(
        flood.elapsed() < Duration::from_secs(2),
        "logging blocked: 20000 records took {:?}",
        flood.elapsed()
    );
    // A guard, not a timing check: on a loaded machine the publishing
    // thread can take a while to work through its queue (CI once exceeded
    // 10 s), and the records are accounted for all the same.
    wait_for("the queue to drain", Duration::from_secs(60), || {
        let s = rosout::stats();
        s.published + s.dropped_queue_full + s.dropped_rate + s.write_failed >= i
    });
    let written = rosout::stats();
    eprintln!("offered {i}, {written:?}");
    assert!(
        written.published > 2 * rosout::DEPTH as u64,
        "expected well over {} records written with no reader: {written:?}",
        rosout::DEPTH
    );
    assert!(written.dropped_queue_full + written.dropped_rate > 0);
    assert_eq!(written.write_failed, 0);
    // rustdds trims the writer's history every 6 s.
    std::thread::sleep(Duration::from_secs(7));

    let late_ctx = dds::context(DOMAIN, &DdsScope::Loopback).unwrap();
    let mut late = RosNode::new(&late_ctx, "/", "late_reader", vec![], NodeOptions::new()).unwrap();
    let qos = rosout::qos().history(History::KeepLast { depth: 100_000 });
    let sub = late
        .subscription::<Log>(rosout::TOPIC, Log::type_name(), qos)
        .unwrap();
    let mut got = Vec::new();
    let start = Instant::now();
    let mut last = Instant::now();
    while start.elapsed() < Duration::from_secs(20)
        && (got.is_empty() || last.elapsed() < Duration::from_secs(3))
    {
        match sub.take().unwrap() {
            Some((log, _)) => {
                got.push(log);
                last = Instant::now();
            }
            None => std::thread::sleep(Duration::from_millis(5)),
        }
    }
    eprintln!(
        "late joiner received {} records (of {} published)",
        got.len(),
        written.published
    );
    assert!(!got.is_empty(), "the late joiner received nothing");
    assert!(
        got.len() <= rosout::DEPTH,
        "the late joiner received {} records, more than the depth {}",
        got.len(),
        rosout::DEPTH
    );
    // The newest ones, in order, as rcl numbers and names them.
    let index = |l: &Log| -> u64 {
        l.msg
            .strip_prefix("record i=")
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("unexpected record {l:?}"))
    };
    assert!(got.windows(2).all(|w| index(&w[0]) < index(&w[1])));
    let r = &got[0];
    assert_eq!((r.level, r.name.as_str()), (Log::INFO, "flood"));
    assert!(r.file.ends_with("rosout_bound.rs"), "{r:?}");
    assert!(r.line > 0 && r.stamp.sec > 1_600_000_000, "{r:?}");
}
