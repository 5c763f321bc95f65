//! `snn-nav experiment`: the experiment in-process, without DDS (the same
//! session and brain as the nodes, so the same seeds give the same table as
//! `snn-nav run`).
//!
//! With `--checkpoint-dir DIR` training writes checkpoints there (at
//! training episode starts, per `launcher.checkpoint` in
//! `config/experiment.yaml`), and SIGINT or SIGTERM writes one at the next
//! episode start and exits. `--resume` goes on from the newest checkpoint
//! that verifies (a torn or corrupt newer one is skipped with a warning
//! naming it) and ends with the results the run would have had.

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, bail};
use clap::Args;
use snn_nav_experiment::checkpoint::{
    CHECKPOINT_KIND, CHECKPOINT_VERSION, CheckpointPolicy, Checkpoints, TrainCheckpoint,
    run_experiment_checkpointed,
};
use snn_nav_experiment::{BrainController, ExperimentError};
use snn_nav_persist::CheckpointStore;

use snn_nav_config::Configs;

use crate::report;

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
    /// Also write the results as JSON to this file (atomically: it holds
    /// the old content or the new, never half of it).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write training checkpoints into this directory.
    #[arg(long)]
    pub checkpoint_dir: Option<PathBuf>,
    /// Training episodes between checkpoints (default:
    /// `launcher.checkpoint.every_episodes`).
    #[arg(long, requires = "checkpoint_dir")]
    pub checkpoint_every_episodes: Option<u32>,
    /// Go on from the newest good checkpoint in `--checkpoint-dir`.
    #[arg(long, requires = "checkpoint_dir")]
    pub resume: bool,
}

/// Set by SIGINT / SIGTERM while checkpointing.
static STOP: AtomicBool = AtomicBool::new(false);

/// Sets [`STOP`] on SIGINT or SIGTERM, from a thread of its own (the
/// experiment itself is synchronous).
fn stop_on_signals() -> anyhow::Result<()> {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .build()?;
    // Register before returning, so that no signal is missed.
    let (mut term, mut int) = rt.block_on(async {
        use tokio::signal::unix::{SignalKind, signal};
        anyhow::Ok((
            signal(SignalKind::terminate())?,
            signal(SignalKind::interrupt())?,
        ))
    })?;
    std::thread::spawn(move || {
        rt.block_on(async {
            tokio::select! {
                _ = term.recv() => {}
                _ = int.recv() => {}
            }
        });
        eprintln!("snn-nav: stopping at the next training episode start, after a checkpoint");
        STOP.store(true, Ordering::Relaxed);
    });
    Ok(())
}

/// Runs the command.
pub fn run(args: &ExperimentArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let c = Configs::load(&args.params_files, &args.params)?;
    let setup = c.setup();
    let t0 = std::time::Instant::now();
    let mut brain = BrainController::new(
        c.brain.brain.clone(),
        c.launcher.seed,
        c.launcher.protocol.record.raster_seconds,
    )?;
    let ck = &c.launcher.checkpoint;
    let store = args.checkpoint_dir.as_ref().map(|dir| {
        CheckpointStore::new(
            dir,
            "experiment",
            CHECKPOINT_KIND,
            CHECKPOINT_VERSION,
            ck.keep,
        )
    });
    let resume = match (&store, args.resume) {
        (Some(store), true) => {
            let Some(loaded) = store.load_latest()? else {
                bail!("--resume: no checkpoint in {}", store.dir().display());
            };
            for (path, e) in &loaded.skipped {
                eprintln!(
                    "snn-nav: warning: skipped bad checkpoint {}: {e}",
                    path.display()
                );
            }
            let info = TrainCheckpoint::decode(&loaded.payload)
                .with_context(|| format!("checkpoint {}", loaded.path.display()))?;
            eprintln!(
                "snn-nav: resumed from checkpoint {} (training episode {}, {:.1} simulated s)",
                loaded.path.display(),
                info.episode(),
                info.train_seconds()
            );
            Some(loaded)
        }
        _ => None,
    };
    let mut sink = |payload: &[u8]| -> Result<(), ExperimentError> {
        let store = store.as_ref().expect("a sink only with a store");
        store
            .save(payload)
            .map(|_| ())
            .map_err(ExperimentError::CheckpointWrite)
    };
    let checkpoints = if store.is_some() {
        stop_on_signals()?;
        Some(Checkpoints {
            policy: CheckpointPolicy {
                every_episodes: args.checkpoint_every_episodes.unwrap_or(ck.every_episodes),
                every_sim_seconds: ck.every_sim_seconds,
            },
            sink: &mut sink,
            stop: Some(&STOP),
        })
    } else {
        None
    };
    let result = run_experiment_checkpointed(
        &setup,
        &mut brain,
        true,
        checkpoints,
        resume.as_ref().map(|l| &l.payload[..]),
    );
    let result = match result {
        Err(ExperimentError::Stopped { episode }) => {
            eprintln!(
                "snn-nav: stopped at training episode {episode}; go on with --resume --checkpoint-dir {}",
                args.checkpoint_dir
                    .as_ref()
                    .map_or(String::new(), |d| d.display().to_string())
            );
            return Ok(());
        }
        r => r?,
    };
    let wall = t0.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        let mut bytes = serde_json::to_vec(&result)?;
        bytes.push(b'\n');
        snn_nav_persist::write_atomic(path, &bytes)?;
    }
    if args.json {
        serde_json::to_writer(&mut *out, &result)?;
        writeln!(out)?;
    } else {
        report::episode_limits(out, &c)?;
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
