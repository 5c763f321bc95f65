//! `snn-nav figures`: the experiment's figures (PNG and SVG) from the JSON
//! that `snn-nav experiment --json` prints.

use std::io::{Read, Write};
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use snn_nav_config::Configs;
use snn_nav_experiment::ExperimentResult;
use snn_nav_figures::{FigureOutcome, write_figures};
use snn_nav_world::WorldConfig;

/// Options of `snn-nav figures`.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// The experiment's results, as `snn-nav experiment --json` prints
    /// them (`-`: standard input), or a recording of `snn-nav run --record`
    /// (a file ending in `.mcap`).
    #[arg(long, value_name = "RESULT.json|RUN.mcap")]
    pub from: PathBuf,
    /// Directory for the figures (created if missing).
    #[arg(long, value_name = "DIR", default_value = "figures")]
    pub out: PathBuf,
    /// The parameter files the experiment ran with: the trajectory panels
    /// regenerate each episode's scenario from the world config and the
    /// launcher's obstacle count.
    #[arg(long = "params-file")]
    pub params_files: Vec<String>,
    /// The overrides the experiment ran with, `NODE:NAME:=VALUE` (the
    /// simulator's and launcher's matter; the brain's are checked like
    /// the rest).
    #[arg(short = 'p', long = "param")]
    pub params: Vec<String>,
}

/// The world the experiment ran in: the simulator's `world` with the
/// launcher's obstacle count, from the shipped files, then `files`, then
/// `overrides`, loaded as `snn-nav experiment` loads them.
pub fn load_world(files: &[String], overrides: &[String]) -> anyhow::Result<WorldConfig> {
    Ok(Configs::load(files, overrides)?.sim.world)
}

/// Runs the command: prints each file written, and each figure skipped
/// with the reason.
pub fn run(args: &FiguresArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let name = args.from.display().to_string();
    let text = if name == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .context("reading the results from standard input")?;
        s
    } else {
        std::fs::read_to_string(&args.from).with_context(|| format!("reading {name}"))?
    };
    let result: ExperimentResult = serde_json::from_str(&text)
        .with_context(|| format!("{name}: not the JSON of `snn-nav experiment --json`"))?;
    draw(&result, args, out)
}

/// Draws `result`'s figures into `args.out` (the world from
/// `args.params_files` and `args.params`): prints each file written, and
/// each figure skipped with the reason. `run` over results read elsewhere
/// (an MCAP recording, in `snn-nav figures --from RUN.mcap`).
pub fn draw(
    result: &ExperimentResult,
    args: &FiguresArgs,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let world = load_world(&args.params_files, &args.params)?;
    for o in write_figures(result, &world, &args.out)? {
        match o {
            FigureOutcome::Written { png, svg, .. } => {
                writeln!(out, "{}", png.display())?;
                writeln!(out, "{}", svg.display())?;
            }
            FigureOutcome::Skipped { name, reason } => {
                writeln!(out, "skipped {name}: {reason}")?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use snn_nav_experiment::PhaseResult;

    #[test]
    fn an_empty_result_skips_every_figure_and_says_so() {
        let dir = tempfile::tempdir().unwrap();
        let from = dir.path().join("result.json");
        let empty = ExperimentResult {
            controller: "none".into(),
            train: PhaseResult::default(),
            test: PhaseResult::default(),
        };
        std::fs::write(&from, serde_json::to_string(&empty).unwrap()).unwrap();
        let args = FiguresArgs {
            from,
            out: dir.path().join("figs"),
            params_files: Vec::new(),
            params: Vec::new(),
        };
        let mut out = Vec::new();
        run(&args, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(
            text.lines().count(),
            snn_nav_figures::FIGURES.len(),
            "{text}"
        );
        assert!(text.lines().all(|l| l.starts_with("skipped ")), "{text}");
    }

    #[test]
    fn the_world_has_the_launchers_obstacle_count() {
        let w = load_world(&[], &["launcher:obstacles:=5".into()]).unwrap();
        assert_eq!(w.obstacles.count, 5);
        let w = load_world(&[], &["brain:seed:=3".into()]).unwrap();
        assert_eq!(w.obstacles.count, 3);
        assert!(load_world(&[], &["nobody:x:=1".into()]).is_err());
    }

    #[test]
    fn a_bad_file_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let from = dir.path().join("nope.json");
        std::fs::write(&from, "{}").unwrap();
        let args = FiguresArgs {
            from: from.clone(),
            out: dir.path().join("figs"),
            params_files: Vec::new(),
            params: Vec::new(),
        };
        let err = run(&args, &mut Vec::new()).unwrap_err();
        assert!(
            format!("{err:#}").contains(&from.display().to_string()),
            "{err:#}"
        );
    }
}
