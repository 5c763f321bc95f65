//! `snn-nav run`, the main job: see `snn_nav_launcher::dds`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;
use clap::Args;
use snn_nav_experiment::baselines::run_baselines;
use snn_nav_launcher::{Configs, dds, report};
use snn_nav_ros::DdsScope;

/// Options of `snn-nav run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Extra parameter files (any of the simulator, brain, launcher
    /// sections).
    #[arg(long = "params-file")]
    pub params_files: Vec<String>,
    /// Overrides `NODE:NAME:=VALUE`, e.g. `launcher:seed:=3`.
    #[arg(short = 'p', long = "param")]
    pub params: Vec<String>,
    /// Where results and figures go.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// DDS domain (default: ROS_DOMAIN_ID, else 77).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Interfaces DDS may use: `loopback` (default), `all`, or local IP
    /// addresses separated by commas.
    #[arg(long)]
    pub dds_interfaces: Option<String>,
    /// ROS namespace of the nodes (several robots can share a domain).
    #[arg(long, default_value = "/")]
    pub namespace: String,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Skip the baselines.
    #[arg(long)]
    pub no_baselines: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(args: &RunArgs, out: &mut dyn std::io::Write) -> anyhow::Result<()> {
    let c = Configs::load(&args.params_files, &args.params)?;
    let domain = dds::domain(args.domain)?;
    let scope = match &args.dds_interfaces {
        Some(s) => DdsScope::parse(s)?,
        None => DdsScope::from_env()?,
    };
    let t0 = Instant::now();
    writeln!(
        out,
        "snn-nav: simulator and brain nodes over DDS (domain {domain}, {}), lockstep",
        if scope == DdsScope::Loopback {
            "loopback"
        } else {
            "widened interfaces"
        }
    )?;
    let place = dds::Placement {
        domain,
        scope: scope.clone(),
        namespace: args.namespace.clone(),
    };
    let result = dds::run_dds_blocking(&c, &place, args.quiet)?;
    let wall = t0.elapsed().as_secs_f64();
    let sim = result.train.sim_seconds + result.test.sim_seconds;
    report::episode_limits(out, &c)?;
    report::print_result(out, &result)?;
    writeln!(
        out,
        "{sim:.0} simulated s over DDS in {wall:.1} wall s ({:.0}x real time)",
        sim / wall
    )?;
    let mut all = vec![result];
    if !args.no_baselines {
        writeln!(out, "baselines, in-process on the same scenarios:")?;
        let b = run_baselines(
            &c.setup(),
            &c.brain.brain_config(),
            &c.launcher.baselines,
            c.launcher.seed,
        )?;
        for r in &b {
            if !r.train.episodes.is_empty() {
                report::row(out, "train", &r.controller, &r.train.rates())?;
            }
            report::row(out, "test", &r.controller, &r.test.rates())?;
        }
        all.extend(b);
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let json = serde_json::json!({
        "seed": c.launcher.seed,
        "obstacles": c.launcher.obstacles,
        "protocol": c.launcher.protocol,
        "wall_seconds": wall,
        "results": &all,
    });
    report::write_results(&args.out, &json, &all)?;
    writeln!(out, "results: {}", args.out.join("results.json").display())?;
    if !args.no_figures {
        let dir = args.out.join("figures");
        let outcomes = snn_nav_figures::write_figures(&all[0], &c.sim.world, &dir)?;
        let written = snn_nav_figures::written_paths(&outcomes).len() / 2;
        writeln!(
            out,
            "figures: {} ({written} figures, PNG and SVG)",
            dir.display()
        )?;
        for o in &outcomes {
            if let snn_nav_figures::FigureOutcome::Skipped { name, reason } = o {
                writeln!(out, "  skipped {name}: {reason}")?;
            }
        }
    }
    Ok(())
}
