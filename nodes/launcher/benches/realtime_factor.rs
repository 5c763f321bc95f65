//! How fast the whole experiment runs, in simulated seconds per wall
//! second: in-process (world + network + learning, one core) and over DDS
//! in lockstep (both nodes in one process, loopback). A bench binary, not a
//! test: `cargo bench -p snn-nav-launcher --bench realtime_factor`.
//!
//! Each measurement trains for `SIM_S` simulated seconds (the paper's
//! protocol with learning on) and is repeated `REPS` times; the median and
//! the spread are printed. In-process, the whole shipped experiment (1000
//! simulated s of training, then 100 testing episodes) is measured too:
//! the first seconds of training, with every weight still at its initial
//! value, are the network's busiest. The machine is shared: compare the
//! figures of one run, not figures across runs.

mod common;

use std::time::Instant;

use common::{median, training_only, whole_shipped};
use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, run_experiment};
use snn_nav_launcher::dds;

const SIM_S: f64 = 200.0;
const REPS: usize = 3;

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` passes nothing
    // useful either: always run, it is short.
    let c = training_only(SIM_S);
    let in_process = |c: &Configs| -> Vec<f64> {
        (0..REPS)
            .map(|_| {
                let mut brain =
                    BrainController::new(c.brain.brain.clone(), c.launcher.seed, 0.0).unwrap();
                let t0 = Instant::now();
                let r = run_experiment(&c.setup(), &mut brain, true).unwrap();
                (r.train.sim_seconds + r.test.sim_seconds) / t0.elapsed().as_secs_f64()
            })
            .collect()
    };
    let local = in_process(&c);
    let whole = whole_shipped();
    let local_whole = in_process(&whole);
    // As `snn-nav run` runs it (`launcher.dds.single_core`), then without
    // the one-CPU pinning, for comparison; each run on a domain of its own.
    let over = |c: &Configs, first_domain: u16| -> Vec<f64> {
        (0..REPS as u16)
            .map(|k| {
                let t0 = Instant::now();
                let place = dds::Placement::loopback(first_domain + k);
                let r = dds::run_dds_blocking(c, &place, true).unwrap();
                r.train.sim_seconds / t0.elapsed().as_secs_f64()
            })
            .collect()
    };
    let over_dds = over(&c, 90);
    let mut spread = c.clone();
    spread.launcher.dds.single_core = false;
    let over_dds_spread = over(&spread, 93);
    let (m, lo, hi) = median(local);
    println!(
        "in-process experiment: median {m:.0}x real time (min {lo:.0}, max {hi:.0}; {REPS} runs of {SIM_S} simulated s)"
    );
    let (mw, low, hiw) = median(local_whole);
    println!(
        "in-process, whole shipped experiment (training {:.0} simulated s + {} testing episodes): median {mw:.0}x (min {low:.0}, max {hiw:.0}; {REPS} runs)",
        whole.launcher.protocol.train.sim_seconds, whole.launcher.protocol.test.episodes
    );
    let (m2, lo2, hi2) = median(over_dds);
    println!(
        "DDS lockstep experiment: median {m2:.0}x real time (min {lo2:.0}, max {hi2:.0}; node start-up included)"
    );
    let (m3, lo3, hi3) = median(over_dds_spread);
    println!(
        "DDS lockstep experiment, threads free to use every CPU (launcher.dds.single_core false): median {m3:.0}x (min {lo3:.0}, max {hi3:.0})"
    );
    println!("ratio in-process / DDS: {:.1}", m / m2);
    println!("ratio DDS one CPU / every CPU: {:.2}", m2 / m3);
}
