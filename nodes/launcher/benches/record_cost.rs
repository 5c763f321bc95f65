//! What recording costs the main job: the experiment over DDS in lockstep
//! (as `snn-nav run` runs it) recording every topic into an MCAP file
//! (`snn-nav run --record`) against the same run without. The goal: the
//! recorded run at least 0.9 times as fast.
//! A bench binary: `cargo bench -p snn-nav-launcher --bench record_cost`.
//!
//! The two settings alternate, `REPS` runs each, every run on a domain of
//! its own; node start-up is included. The
//! machine is shared: compare the figures of one run.

mod common;

use std::time::Instant;

use common::{median, training_only};
use snn_nav_launcher::dds;

const SIM_S: f64 = 200.0;
const REPS: u16 = 5;

fn main() {
    let c = training_only(SIM_S);
    let dir = tempfile::tempdir().expect("temporary folder");
    let run = |domain: u16, record: bool| -> f64 {
        let opts = dds::RunOptions {
            record: record.then(|| dir.path().join(format!("run{domain}.mcap"))),
            live: None,
        };
        let t0 = Instant::now();
        let (r, _) = dds::run_dds_blocking_with(&c, &dds::Placement::loopback(domain), true, &opts)
            .expect("DDS run");
        r.train.sim_seconds / t0.elapsed().as_secs_f64()
    };
    let (mut plain, mut recorded) = (Vec::new(), Vec::new());
    for k in 0..REPS {
        plain.push(run(210 + 2 * k, false));
        recorded.push(run(211 + 2 * k, true));
    }
    let bytes: u64 = std::fs::read_dir(dir.path())
        .expect("recordings")
        .filter_map(|e| e.ok()?.metadata().ok())
        .map(|m| m.len())
        .sum();
    let (p, plo, phi) = median(plain);
    let (r, rlo, rhi) = median(recorded);
    println!(
        "DDS lockstep, not recorded: median {p:.0}x real time (min {plo:.0}, max {phi:.0}; {REPS} runs of {SIM_S} simulated s)"
    );
    println!(
        "DDS lockstep, recorded to MCAP: median {r:.0}x real time (min {rlo:.0}, max {rhi:.0}; {:.1} MB per run)",
        bytes as f64 / f64::from(REPS) / 1e6
    );
    println!("ratio recorded / not recorded speed: {:.2}", r / p);
}
