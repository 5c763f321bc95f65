//! One training run of the main job over DDS lockstep (as `snn-nav run`
//! runs it: both nodes in this process, pinned to one CPU) or in-process,
//! and its real-time factor: a target for `perf stat` / `perf record`,
//! without the bench's repetitions.
//!
//! ```sh
//! cargo build --profile bench -p snn-nav-launcher --example lockstep_profile
//! perf stat -e context-switches,syscalls:sys_enter_sendto target/release/examples/lockstep_profile 200
//! target/release/examples/lockstep_profile 1000 in-process
//! ```
//!
//! Arguments: the simulated seconds of training (default 100), then
//! `in-process` for the experiment without DDS, or `whole` for the shipped
//! experiment in-process (training and testing, as the bench's "whole
//! shipped experiment"; the seconds are then ignored). The DDS run uses
//! domain 97 on loopback.

use std::time::Instant;

use anyhow::{Context, bail};
use snn_nav_experiment::{BrainController, run_experiment};
use snn_nav_launcher::dds;

// The benchmarks' trimmed configs: the same run as the bench's.
#[path = "../benches/common/mod.rs"]
#[allow(dead_code)]
mod common;
use common::{training_only, whole_shipped};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = match args.next() {
        Some(a) => a
            .parse()
            .with_context(|| format!("simulated seconds: {a:?} is not a number"))?,
        None => 100.0,
    };
    let (in_process, whole) = match args.next().as_deref() {
        None => (false, false),
        Some("in-process") => (true, false),
        Some("whole") => (true, true),
        Some(other) => bail!("unknown argument {other:?} (expected `in-process` or `whole`)"),
    };
    let c = if whole {
        whole_shipped()
    } else {
        training_only(seconds)
    };
    let t0 = Instant::now();
    let sim_seconds = if in_process {
        let mut brain = BrainController::new(c.brain.brain.clone(), c.launcher.seed, 0.0)?;
        let r = run_experiment(&c.setup(), &mut brain, true)?;
        r.train.sim_seconds + r.test.sim_seconds
    } else {
        let place = dds::Placement::loopback(97);
        dds::run_dds_blocking(&c, &place, true)?.train.sim_seconds
    };
    println!(
        "{sim_seconds:.0} simulated s in {:.2} wall s: {:.1}x real time",
        t0.elapsed().as_secs_f64(),
        sim_seconds / t0.elapsed().as_secs_f64()
    );
    Ok(())
}
