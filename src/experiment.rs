//! `snn-nav experiment`: the experiment in-process, without DDS (the same
//! session and brain as the nodes, so the same seeds give the same table as
//! `snn-nav run`).

use std::io::Write;

use clap::Args;
use snn_nav_experiment::{BrainController, run_experiment};

use snn_nav_launcher::{Configs, report};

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
        report::print_result(out, &result)?;
        let sim = result.train.sim_seconds + result.test.sim_seconds;
        writeln!(
            out,
            "{sim:.0} simulated s in {wall:.1} wall s ({:.0}x real time)",
            sim / wall
        )?;
    }
    Ok(())
}
