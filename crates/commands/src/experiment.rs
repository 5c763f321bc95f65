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
    /// Extra parameter files (any of the simulator, brain, reward, launcher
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
    /// Write the trained network here, for the brain node's `state_file`
    /// (default: `brain.state` beside `--out`, else
    /// `results/brain.state`).
    #[arg(long, conflicts_with = "no_state")]
    pub state: Option<PathBuf>,
    /// Do not write the trained network.
    #[arg(long)]
    pub no_state: bool,
}

impl ExperimentArgs {
    /// Where the trained network goes, if anywhere.
    pub fn state_path(&self) -> Option<PathBuf> {
        if self.no_state {
            return None;
        }
        Some(self.state.clone().unwrap_or_else(|| {
            let dir = match self.out.as_ref().and_then(|o| o.parent()) {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                Some(_) => PathBuf::from("."),
                None => PathBuf::from("results"),
            };
            dir.join("brain.state")
        }))
    }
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
        // Standard output holds the JSON alone.
        if let Some(path) = args.state_path() {
            report::deploy(&mut std::io::stderr(), &c, brain.brain().network(), &path)?;
        }
    } else {
        report::episode_limits(out, &c)?;
        report::print_result(out, &result)?;
        let sim = result.train.sim_seconds + result.test.sim_seconds;
        writeln!(
            out,
            "{sim:.0} simulated s in {wall:.1} wall s ({:.0}x real time)",
            sim / wall
        )?;
        if let Some(path) = args.state_path() {
            report::deploy(out, &c, brain.brain().network(), &path)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use snn_nav_brain::trained::{self, RobotRecord};

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: ExperimentArgs,
    }

    /// A short experiment writes the trained network with the robot it was
    /// trained on, prints how to run it, and a brain for another robot that
    /// loads it learns what differs, by name.
    #[test]
    fn an_experiment_deploys_its_trained_network() {
        let dir = tempfile::tempdir().unwrap();
        let results = dir.path().join("out").join("results.json");
        let cli = Cli::parse_from([
            "experiment",
            "-p",
            "launcher:protocol.train.sim_seconds:=3.0",
            "-p",
            "launcher:protocol.test.episodes:=1",
            "-p",
            "launcher:protocol.test.timeout:=2.0",
            "-p",
            "launcher:protocol.record.raster_seconds:=0.0",
            "--out",
            results.to_str().unwrap(),
        ]);
        let mut out = Vec::new();
        run(&cli.args, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let state = dir.path().join("out").join("brain.state");
        assert!(
            text.contains(&format!("trained network: {}", state.display())),
            "{text}"
        );
        assert!(
            text.contains(
                "snn-nav node brain --ros-args -p robot:=turtlebot3_burger -p state_file:="
            ) && text.contains("-p phase:=test"),
            "{text}"
        );
        let t = trained::decode(&snn_nav_persist::read_file(&state).unwrap()).unwrap();
        let burger = Configs::load(&[], &[]).unwrap();
        let recorded = t.robot.expect("a robot record");
        assert_eq!(
            recorded,
            RobotRecord::of("turtlebot3_burger", &burger.brain.brain)
        );
        snn_nav_spiking::Network::decode_matching(&t.network, &burger.brain.brain.network)
            .expect("the network the shipped brain runs");
        let epuck = Configs::load(&[], &["robot:=epuck2".into()]).unwrap();
        let diff = recorded.differences(&RobotRecord::of("epuck2", &epuck.brain.brain));
        assert_eq!(
            diff[0],
            "robot profile trained \"turtlebot3_burger\", here \"epuck2\""
        );
        assert!(
            diff.iter()
                .any(|d| d == "decoding.limits.wheel_radius trained 0.033, here 0.0205"),
            "{diff:?}"
        );
    }
}
