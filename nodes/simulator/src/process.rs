//! The simulator node as an operating-system process (`snn-nav-simulator`,
//! and `snn-nav node simulator`).

use anyhow::Context as _;
use snn_nav_ros::process::NodeProcess;

use snn_nav_config::SimulatorParams;
use snn_nav_record::NodeRecording;

use crate::{Control, SimulatorNode};

/// Runs the node with command-line `args` (without the program name) until
/// SIGINT or SIGTERM, or until its `episodes.count` episodes are done.
pub fn run_process(args: Vec<String>) -> anyhow::Result<()> {
    let Some(p) = NodeProcess::from_args("snn-nav-simulator", "simulator", args)? else {
        return Ok(());
    };
    let files = snn_nav_config::load::read_files(&p.ros.params_files)?;
    let tree = snn_nav_config::load::tree::<SimulatorParams>(
        &p.namespace,
        &p.name,
        &files,
        &p.ros.params,
    )?;
    let params = snn_nav_config::load::typed::<SimulatorParams>(&tree)?;
    p.run(|ctx, p| async move {
        let world = Some(params.world.clone());
        let recording =
            NodeRecording::start(&params.record, &p.namespace, &p.name, &p.ros.remaps, world)
                .context("the node's recording (parameter record)")?;
        let (recording, tap) = recording.unzip();
        let (node, handle) = SimulatorNode::new_tapped(
            &ctx,
            &p.namespace,
            &p.name,
            p.ros.remaps.clone(),
            params,
            tap,
        )?;
        if let Some(r) = &recording {
            r.ready();
        }
        let node = node.exit_when_done(true).serve_parameters(tree)?;
        tokio::spawn(async move {
            snn_nav_ros::signals::shutdown().await;
            handle.send(Control::Shutdown);
        });
        let summary = node.run().await.context("simulator");
        if let Some(r) = recording {
            r.finish().context("the node's recording")?;
        }
        let summary = summary?;
        tracing::info!("simulator stopped: {summary}");
        anyhow::Ok(())
    })
}
