//! `snn-nav run`, the main job: see `snn_nav_launcher::dds`.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use snn_nav_commands::report;
use snn_nav_config::Configs;
use snn_nav_launcher::{dds, secure};
use snn_nav_ros::DdsScope;
use snn_nav_ros::security::SecurityOptions;

/// Options of `snn-nav run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Extra parameter files (any of the simulator, brain, reward, launcher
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
    /// Run with DDS Security enforced: a throw-away keystore in
    /// `OUT/keystore` gives each node its enclave (else the ROS_SECURITY_*
    /// variables decide, as for any ROS 2 node).
    #[arg(long)]
    pub secure: bool,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Skip the baselines.
    #[arg(long)]
    pub no_baselines: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Record every topic of the nodes, the robot's pose (`/tf`) and the
    /// arena (markers) into this MCAP file (ROS 2 encoding: `ros2 bag`,
    /// Foxglove).
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Serve the live view while the run trains: the Foxglove WebSocket
    /// protocol on 127.0.0.1:PORT (default 8765; loopback only). Open it
    /// in Foxglove with `docs/foxglove-layout.json`.
    #[arg(long, value_name = "PORT", num_args = 0..=1, default_missing_value = "8765")]
    pub live: Option<u16>,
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
    let security = if args.secure {
        let dir = args.out.join("keystore");
        let opts = secure::throwaway_keystore(&dir, &args.namespace)?;
        writeln!(
            out,
            "DDS security enforced: throw-away keystore {}",
            dir.display()
        )?;
        opts
    } else {
        SecurityOptions::from_env()
    };
    let place = dds::Placement {
        domain,
        scope: scope.clone(),
        namespace: args.namespace.clone(),
        security,
    };
    let live = args
        .live
        .map(|port| std::net::SocketAddr::from(([127, 0, 0, 1], port)));
    if let Some(a) = live {
        writeln!(out, "live view: ws://{a} (Foxglove WebSocket)")?;
        out.flush()?;
    }
    let opts = dds::RunOptions {
        record: args.record.clone(),
        live,
    };
    let (result, net) = dds::run_dds_blocking_with(&c, &place, args.quiet, &opts)?;
    if let Some(path) = &args.record {
        writeln!(out, "recording: {}", path.display())?;
    }
    let wall = t0.elapsed().as_secs_f64();
    let sim = result.train.sim_seconds + result.test.sim_seconds;
    report::episode_limits(out, &c)?;
    report::print_result(out, &result)?;
    writeln!(
        out,
        "{sim:.0} simulated s over DDS in {wall:.1} wall s ({:.0}x real time)",
        sim / wall
    )?;
    report::deploy(out, &c, &net, &args.out.join("brain.state"))?;
    report::finish(
        out,
        &c,
        result,
        wall,
        &report::Outputs {
            dir: args.out.clone(),
            baselines: !args.no_baselines,
            figures: !args.no_figures,
        },
    )
}
