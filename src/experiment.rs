//! `snn-nav experiment`: the experiment in-process, without DDS (the same
//! session and brain as the nodes, so the same seeds give the same table as
//! `snn-nav run`).

use std::io::Write;

use clap::Args;
use snn_nav_experiment::{BrainController, ExperimentResult, Rates, run_experiment};

use crate::setup::Configs;

/// Options of `snn-nav experiment`.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// Extra parameter files (any of the simulator, brain, launcher
    /// sections).
    #[arg(long = "params-file")]
    pub params_files: Vec<String>,
    /// Overrides `NODE:NAME:=VALUE`, e.g. `brain:decoding.turn_gain:=4.0`.
    #[arg(short = 'p', long = "param")]
    pub params: Vec<String>,
    /// Print the results as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One results row.
pub fn row(out: &mut dyn Write, phase: &str, name: &str, r: &Rates) -> std::io::Result<()> {
    writeln!(
        out,
        "{name:<12} {phase:<6} {:>5} {:>8.1} {:>8.1} {:>8.1} {:>10.1} {:>7.2}",
        r.episodes,
        100.0 * r.reached,
        100.0 * r.collided,
        100.0 * r.timed_out,
        r.mean_time_to_target,
        r.path_ratio
    )
}

/// The table header.
pub fn header(out: &mut dyn Write) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<12} {:<6} {:>5} {:>8} {:>8} {:>8} {:>10} {:>7}",
        "controller", "phase", "n", "reached%", "collide%", "timeout%", "t_target_s", "path/d"
    )
}

/// Prints one experiment's table.
pub fn print_result(out: &mut dyn Write, r: &ExperimentResult) -> std::io::Result<()> {
    header(out)?;
    if !r.train.episodes.is_empty() {
        row(out, "train", &r.controller, &r.train.rates())?;
    }
    row(out, "test", &r.controller, &r.test.rates())
}

/// Runs the command.
pub fn run(args: &ExperimentArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let c = Configs::load(&args.params_files, &args.params)?;
    let setup = c.setup();
    let t0 = std::time::Instant::now();
    let mut brain = BrainController::new(
        c.brain.brain_config(),
        c.launcher.seed,
        c.launcher.protocol.record.raster_seconds,
    )?;
    let result = run_experiment(&setup, &mut brain, true)?;
    let wall = t0.elapsed().as_secs_f64();
    if args.json {
        serde_json::to_writer(&mut *out, &result)?;
        writeln!(out)?;
    } else {
        print_result(out, &result)?;
        let sim = result.train.sim_seconds + result.test.sim_seconds;
        writeln!(
            out,
            "{sim:.0} simulated s in {wall:.1} wall s ({:.0}x real time)",
            sim / wall
        )?;
    }
    Ok(())
}
