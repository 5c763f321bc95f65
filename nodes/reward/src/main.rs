//! `snn-nav-reward`: the reward node as a process.
//!
//! ```text
//! snn-nav-reward [--dds-interfaces loopback|all|IP,...] [--ros-args ...]
//! ```

use clap::Parser;
use snn_nav_reward_node::{RewardNode, RewardParams};
use snn_nav_ros::{DdsScope, RosArgs, dds};

/// The snn-nav reward node.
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
    let cli = Cli::parse_from(std::iter::once("snn-nav-reward".to_owned()).chain(rest));
    snn_nav_ros::logging::init(ros.log_level.as_deref());
    let scope = match &cli.dds_interfaces {
        Some(s) => DdsScope::parse(s)?,
        None => DdsScope::from_env()?,
    };
    let domain = dds::domain_id_from_env()?;
    let ns = ros.namespace.clone().unwrap_or_else(|| "/".into());
    let name = ros.node_name.clone().unwrap_or_else(|| "reward".into());
    let params = RewardParams::load(&ns, &name, &ros.params_files, &ros.params)?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let ctx = dds::context(domain, &scope)?;
        let node = RewardNode::new(&ctx, &ns, &name, ros.remaps.clone(), params)?;
        node.run(snn_nav_ros::signals::shutdown()).await?;
        anyhow::Ok(())
    })
}
