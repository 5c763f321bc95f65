//! The Fast DDS test peer (`tests/fastdds/`, built by
//! `scripts/setup-fastdds.sh`) as the interop tests run it.
#![allow(dead_code)]

use std::time::Duration;

use serde_json::Value;
use snn_nav_testkit::{Running, fastdds};

/// Deadline of every peer process (each also has its own `--timeout`).
pub const LIMIT: Duration = Duration::from_secs(60);

pub fn peer(domain: u16, what: &str, args: &[&str]) -> Running {
    Running::spawn(format!("fastdds-peer {what}"), fastdds(domain, args), LIMIT)
}

/// Its stdout (it must have succeeded), and its timing notes echoed to the
/// test's stderr (`cargo test -- --nocapture` shows discovery times).
pub async fn finish(mut r: Running) -> String {
    tokio::task::spawn_blocking(move || {
        let out = r.stdout();
        let err = String::from_utf8_lossy(&r.output().unwrap().stderr).into_owned();
        for l in err.lines().filter(|l| l.contains(" after ")) {
            eprintln!("[{}] {l}", r.what());
        }
        out
    })
    .await
    .unwrap()
}

/// Exit code and stderr of a run that is expected to fail.
pub async fn finish_failed(mut r: Running) -> (Option<i32>, String, String) {
    tokio::task::spawn_blocking(move || {
        let out = r.wait();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    })
    .await
    .unwrap()
}

pub fn json_lines(what: &str, out: &str) -> Vec<Value> {
    let v: Vec<Value> = out
        .lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{what}: bad JSON {l:?}: {e}")))
        .collect();
    assert!(!v.is_empty(), "{what}: no JSON line in {out:?}");
    v
}

/// The number at a dotted path (the peer writes non-finite floats as the
/// strings "inf", "-inf", "nan").
// Not every test binary that includes `common` uses it (as `dead_code`).
#[allow(unused_imports)]
pub use snn_nav_testkit::json_f64 as f;
