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
    let files = snn_nav_config::load::read_files(&p.ros.params_files)?;
    let tree =
        snn_nav_config::load::tree::<RewardParams>(&p.namespace, &p.name, &files, &p.ros.params)?;
    let params = snn_nav_config::load::typed::<RewardParams>(&tree)?;
    p.run(|ctx, p| async move {
        let node = RewardNode::new(&ctx, &p.namespace, &p.name, p.ros.remaps.clone(), params)?
            .serve_parameters(tree)?;
        node.run(snn_nav_ros::signals::shutdown()).await?;
        anyhow::Ok(())
    })
}
