//! `snn-nav record`: records nodes run by hand (`snn-nav node ...`, or a
//! real robot and the brain) into MCAP and/or serves the live view, as
//! `snn-nav run --record/--live` does for its own nodes (see
//! `snn_nav_record`).

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context as _, bail};
use clap::Args;
use ros2_client::NodeOptions;
use snn_nav_config::Configs;
use snn_nav_record::{RecordOptions, Recorder};
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::{DdsScope, RosNode, dds};

/// Options of `snn-nav record`.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// The MCAP file to write (optional with `--live`).
    #[arg(value_name = "FILE.mcap")]
    pub file: Option<PathBuf>,
    /// Also serve the live view (Foxglove WebSocket) on 127.0.0.1:PORT
    /// (default 8765).
    #[arg(long, value_name = "PORT", num_args = 0..=1, default_missing_value = "8765")]
    pub live: Option<u16>,
    /// DDS domain (default: ROS_DOMAIN_ID, else 0, as the nodes).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Interfaces DDS may use: `loopback` (default), `all`, or local IP
    /// addresses separated by commas.
    #[arg(long)]
    pub dds_interfaces: Option<String>,
    /// ROS namespace of the nodes to record.
    #[arg(long, default_value = "/")]
    pub namespace: String,
    /// `cmd_vel` carries `geometry_msgs/TwistStamped` (else `Twist`).
    #[arg(long)]
    pub twist_stamped: bool,
    /// Stop after this many wall seconds (default: at Ctrl-C).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
}

/// Runs the command: records until Ctrl-C (or `--duration`).
pub fn run(args: &RecordArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if args.file.is_none() && args.live.is_none() {
        bail!("nothing to do: name a FILE.mcap, or --live, or both");
    }
    let domain = match args.domain {
        Some(d) => dds::parse_domain_id(&d.to_string())?,
        None => dds::domain_id_from_env()?,
    };
    let scope = match &args.dds_interfaces {
        Some(s) => DdsScope::parse(s)?,
        None => DdsScope::from_env()?,
    };
    // The arena's obstacles come from the shipped world.
    let world = Configs::load(&[], &[])?.sim.world;
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("starting the async runtime")?;
    rt.block_on(async {
        let ctx = dds::context(domain, &scope)?;
        // `/clock` is global; a namespaced simulator publishes its own.
        let remaps = if args.namespace == "/" {
            Vec::new()
        } else {
            vec![RemapRule::parse("/clock:=clock")?]
        };
        let mut node = RosNode::new(
            &ctx,
            &args.namespace,
            "recorder",
            remaps,
            NodeOptions::new(),
        )?;
        let rec = Recorder::start(
            &mut node,
            RecordOptions {
                path: args.file.clone(),
                live: args
                    .live
                    .map(|p| std::net::SocketAddr::from(([127, 0, 0, 1], p))),
                world: Some(world),
                cmd_vel_stamped: args.twist_stamped,
                writer_init: None,
            },
        )?;
        if let Some(f) = &args.file {
            writeln!(out, "recording domain {domain} into {}", f.display())?;
        }
        if let Some(a) = rec.live_addr() {
            writeln!(out, "live view: ws://{a} (Foxglove WebSocket)")?;
        }
        writeln!(out, "Ctrl-C stops")?;
        out.flush()?;
        match args.duration {
            Some(s) => tokio::time::sleep(Duration::from_secs_f64(s.max(0.0))).await,
            None => tokio::signal::ctrl_c()
                .await
                .context("waiting for Ctrl-C")?,
        }
        let summary = tokio::task::spawn_blocking(move || rec.finish()).await??;
        if let Some(f) = &summary.path {
            writeln!(out, "{}: {} messages", f.display(), summary.messages)?;
        }
        Ok(())
    })
}
