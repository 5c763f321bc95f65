//! The results table, JSON and CSV.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use snn_nav_config::Configs;
use snn_nav_experiment::baselines::run_baselines;
use snn_nav_experiment::{ExperimentResult, Rates};
use snn_nav_figures::FigureOutcome;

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

/// Says how long episodes may last in each phase (the `timeout%` column's
/// limit): `world.episode.timeout` in training, `protocol.test.timeout`
/// (or the world's) in testing.
pub fn episode_limits(out: &mut dyn Write, c: &Configs) -> std::io::Result<()> {
    let world = c.sim.world.episode.timeout;
    writeln!(
        out,
        "episodes end on reaching, collision or timeout: {world} s in training, {} s in testing",
        c.launcher.protocol.test.timeout_in(world)
    )
}

/// Prints one experiment's table (training row only if it trained).
pub fn print_result(out: &mut dyn Write, r: &ExperimentResult) -> std::io::Result<()> {
    header(out)?;
    if !r.train.episodes.is_empty() {
        row(out, "train", &r.controller, &r.train.rates())?;
    }
    row(out, "test", &r.controller, &r.test.rates())
}

/// The per-episode CSV.
pub fn episodes_csv(results: &[ExperimentResult]) -> String {
    let mut s = String::from(
        "controller,phase,episode,scenario_seed,outcome,duration_s,path_length_m,straight_line_distance_m\n",
    );
    for r in results {
        for (phase, p) in [("train", &r.train), ("test", &r.test)] {
            for e in &p.episodes {
                s += &format!(
                    "{},{phase},{},{},{},{},{},{}\n",
                    r.controller,
                    e.episode,
                    e.scenario_seed.map_or(String::new(), |x| x.to_string()),
                    e.outcome.map_or("truncated", |o| o.as_str()),
                    e.duration,
                    e.path_length,
                    e.straight_line_distance
                );
            }
        }
    }
    s
}

/// Writes `results.json` and `episodes.csv` atomically into `dir`.
pub fn write_results(
    dir: &Path,
    json: &serde_json::Value,
    results: &[ExperimentResult],
) -> anyhow::Result<()> {
    let bytes = serde_json::to_vec_pretty(json)?;
    snn_nav_persist::write_atomic(&dir.join("results.json"), &bytes)?;
    snn_nav_persist::write_atomic(&dir.join("episodes.csv"), episodes_csv(results).as_bytes())?;
    Ok(())
}

/// What [`finish`] writes after the main experiment.
#[derive(Debug, Clone)]
pub struct Outputs {
    /// Where results and figures go.
    pub dir: PathBuf,
    /// Run the baselines in-process on the same scenarios.
    pub baselines: bool,
    /// Draw the figures.
    pub figures: bool,
}

/// After the main experiment: the baselines on the same scenarios (their
/// rows printed), `results.json` and `episodes.csv`, and the figures, each
/// announced on `out`.
pub fn finish(
    out: &mut dyn Write,
    c: &Configs,
    result: ExperimentResult,
    wall_seconds: f64,
    outputs: &Outputs,
) -> anyhow::Result<()> {
    let mut all = vec![result];
    if outputs.baselines {
        writeln!(out, "baselines, in-process on the same scenarios:")?;
        let b = run_baselines(
            &c.setup(),
            &c.brain.brain,
            &c.launcher.baselines,
            c.launcher.seed,
        )?;
        for r in &b {
            if !r.train.episodes.is_empty() {
                row(out, "train", &r.controller, &r.train.rates())?;
            }
            row(out, "test", &r.controller, &r.test.rates())?;
        }
        all.extend(b);
    }
    let dir = &outputs.dir;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let json = serde_json::json!({
        "seed": c.launcher.seed,
        "obstacles": c.launcher.obstacles,
        "protocol": c.launcher.protocol,
        "wall_seconds": wall_seconds,
        "results": &all,
    });
    write_results(dir, &json, &all)?;
    writeln!(out, "results: {}", dir.join("results.json").display())?;
    if outputs.figures {
        let fig_dir = dir.join("figures");
        let outcomes = snn_nav_figures::write_figures(&all[0], &c.sim.world, &fig_dir)?;
        let written = snn_nav_figures::written_paths(&outcomes).len() / 2;
        writeln!(
            out,
            "figures: {} ({written} figures, PNG and SVG)",
            fig_dir.display()
        )?;
        for o in &outcomes {
            if let FigureOutcome::Skipped { name, reason } = o {
                writeln!(out, "  skipped {name}: {reason}")?;
            }
        }
    }
    Ok(())
}

/// Writes the trained network `net` to `path` (atomically, as the brain
/// node's `state_file` is written: the robot it was trained on recorded
/// with it) and prints the command that runs it on the robot.
pub fn deploy(
    out: &mut dyn Write,
    c: &Configs,
    net: &snn_nav_spiking::Network,
    path: &Path,
) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let record = snn_nav_brain::trained::RobotRecord::of(c.robot(), &c.brain.brain);
    snn_nav_persist::write_atomic(path, &snn_nav_brain::trained::encode(&record, net))?;
    writeln!(out, "trained network: {}", path.display())?;
    writeln!(out, "run it on the robot: {}", deploy_command(c, path))?;
    Ok(())
}

/// The command that runs the trained network in `path` on a real robot:
/// the brain node, frozen (`phase:=test`), on the wall clock, with the
/// robot profile it was trained on. The path is made absolute so that the
/// command works from any directory.
pub fn deploy_command(c: &Configs, path: &Path) -> String {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    format!(
        "snn-nav node brain --ros-args -p robot:={} -p state_file:={} -p phase:=test -p time_mode:=realtime",
        c.robot(),
        abs.display()
    )
}
