//! The results table, JSON and CSV.

use std::io::Write;
use std::path::Path;

use snn_nav_experiment::{ExperimentResult, Rates};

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
pub fn episode_limits(out: &mut dyn Write, c: &crate::Configs) -> std::io::Result<()> {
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
