//! The node as an operating-system process (`snn-nav-scan-to-range`, and
//! `snn-nav node scan_to_range`).

use snn_nav_config::ScanParams;
use snn_nav_ros::process::NodeProcess;

use crate::ScanNode;

/// Runs the node with command-line `args` (without the program name) until
/// SIGINT or SIGTERM.
pub fn run_process(args: Vec<String>) -> anyhow::Result<()> {
    let Some(p) = NodeProcess::from_args("snn-nav-scan-to-range", "scan_to_range", args)? else {
        return Ok(());
    };
    let files = snn_nav_config::load::read_files(&p.ros.params_files)?;
    let tree =
        snn_nav_config::load::tree::<ScanParams>(&p.namespace, &p.name, &files, &p.ros.params)?;
    let params = snn_nav_config::load::typed::<ScanParams>(&tree)?;
    p.run(|ctx, p| async move {
        let node = ScanNode::new(&ctx, &p.namespace, &p.name, p.ros.remaps.clone(), params)?
            .serve_parameters(tree)?;
        let summary = node.run(snn_nav_ros::signals::shutdown()).await?;
        tracing::info!(?summary, "scan_to_range stopped");
        anyhow::Ok(())
    })
}
