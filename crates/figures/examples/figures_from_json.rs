//! Writes the figures of an `ExperimentResult` JSON file (as written by
//! `snn-nav experiment --json`) without building the launcher:
//!
//! ```text
//! cargo run --release -p snn-nav-figures --example figures_from_json -- RESULT.json [OUT_DIR]
//! ```
//!
//! The world is the shipped simulator config with the shipped launcher's
//! obstacle count (as `snn-nav figures` loads it, without user files).

use std::path::PathBuf;

use snn_nav_config::{ParamFile, shipped};
use snn_nav_experiment::ExperimentResult;
use snn_nav_world::WorldConfig;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let input = args
        .next()
        .ok_or("usage: figures_from_json RESULT.json [OUT_DIR]")?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "figures".into()));
    let text = std::fs::read_to_string(&input).map_err(|e| format!("{input}: {e}"))?;
    let result: ExperimentResult =
        serde_json::from_str(&text).map_err(|e| format!("{input}: {e}"))?;
    let mut world: WorldConfig = ParamFile::parse(shipped::SIMULATOR, "config/simulator.yaml")?
        .node_params("/", "simulator")?
        .deserialize_at(&["world"])?;
    let obstacles: u32 = ParamFile::parse(shipped::EXPERIMENT, "config/experiment.yaml")?
        .node_params("/", "launcher")?
        .deserialize_at(&["obstacles"])?;
    world.obstacles.count = obstacles;
    let t0 = std::time::Instant::now();
    for o in snn_nav_figures::write_figures(&result, &world, &out)? {
        match o {
            snn_nav_figures::FigureOutcome::Written { png, svg, .. } => {
                println!("{}\n{}", png.display(), svg.display());
            }
            snn_nav_figures::FigureOutcome::Skipped { name, reason } => {
                println!("skipped {name}: {reason}");
            }
        }
    }
    eprintln!("{:.2} s", t0.elapsed().as_secs_f64());
    Ok(())
}
