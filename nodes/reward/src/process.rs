//! The reward node as an operating-system process (`snn-nav-reward`, and
//! `snn-nav node reward`).

use snn_nav_ros::process::NodeProcess;

use snn_nav_config::RewardParams;

use crate::RewardNode;

/// Runs the node with command-line `args` (without the program name) until
/// SIGINT or SIGTERM.
pub fn run_process(args: Vec<String>) -> anyhow::Result<()> {
    let Some(p) = NodeProcess::from_args("snn-nav-reward", "reward", args)? else {
        return Ok(());
    };
    let params = snn_nav_config::load::<RewardParams>(
        &p.namespace,
        &p.name,
        &p.ros.params_files,
        &p.ros.params,
    )?;
    p.run(|ctx, p| async move {
        let node = RewardNode::new(&ctx, &p.namespace, &p.name, p.ros.remaps.clone(), params)?;
        node.run(snn_nav_ros::signals::shutdown()).await?;
        anyhow::Ok(())
    })
}
