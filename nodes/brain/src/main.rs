//! `snn-nav-brain`: the brain node as a process.
//!
//! ```text
//! snn-nav-brain [--dds-interfaces loopback|all|IP,...] \
//!     [--ros-args -r __ns:=/robot1 -p phase:=test -p state_file:=brain.state]
//! ```

use anyhow::Context as _;
use clap::Parser;
use snn_nav_brain_node::{BrainNode, BrainParams};
use snn_nav_ros::{DdsScope, RosArgs, dds};

/// The snn-nav brain node.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// Interfaces DDS may use: `loopback` (default), `all`, or local IP
    /// addresses separated by commas. Also read from SNN_NAV_DDS_INTERFACES.
    #[arg(long)]
    dds_interfaces: Option<String>,
}

fn main() -> anyhow::Result<()> {
    let (ros, rest) = RosArgs::split(std::env::args().skip(1))?;
    let cli = Cli::parse_from(std::iter::once("snn-nav-brain".to_owned()).chain(rest));
    snn_nav_ros::logging::init(ros.log_level.as_deref());
    let scope = match &cli.dds_interfaces {
        Some(s) => DdsScope::parse(s)?,
        None => DdsScope::from_env()?,
    };
    let domain = dds::domain_id_from_env()?;
    let ns = ros.namespace.clone().unwrap_or_else(|| "/".into());
    let name = ros.node_name.clone().unwrap_or_else(|| "brain".into());
    let params = BrainParams::load(&ns, &name, &ros.params_files, &ros.params)?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let ctx = dds::context(domain, &scope)?;
        let (node, handle) = BrainNode::new(&ctx, &ns, &name, ros.remaps.clone(), params)?;
        tokio::spawn(async move {
            snn_nav_ros::signals::shutdown().await;
            handle.shutdown();
        });
        let summary = node.run().await.context("brain")?;
        tracing::info!(?summary, "brain stopped");
        anyhow::Ok(())
    })
}
