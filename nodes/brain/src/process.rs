//! The brain node as an operating-system process (`snn-nav-brain`, and
//! `snn-nav node brain`). SIGINT and SIGTERM stop it cleanly: it saves its
//! state file and a last checkpoint first.

use anyhow::Context as _;
use snn_nav_ros::process::NodeProcess;

use snn_nav_config::BrainParams;
use snn_nav_record::NodeRecording;

use crate::BrainNode;

/// Runs the node with command-line `args` (without the program name) until
/// SIGINT or SIGTERM.
pub fn run_process(args: Vec<String>) -> anyhow::Result<()> {
    let Some(p) = NodeProcess::from_args("snn-nav-brain", "brain", args)? else {
        return Ok(());
    };
    let files = snn_nav_config::load::read_files(&p.ros.params_files)?;
    let tree =
        snn_nav_config::load::tree::<BrainParams>(&p.namespace, &p.name, &files, &p.ros.params)?;
    let params = snn_nav_config::load::typed::<BrainParams>(&tree)?;
    p.run(|ctx, p| async move {
        let recording = NodeRecording::start(
            &params.node.record,
            &p.namespace,
            &p.name,
            &p.ros.remaps,
            None,
        )
        .context("the node's recording (parameter record)")?;
        let (recording, tap) = recording.unzip();
        let (node, handle) = BrainNode::new_tapped(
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
        let node = node.serve_parameters(tree)?;
        tokio::spawn(async move {
            snn_nav_ros::signals::shutdown().await;
            handle.shutdown();
        });
        let summary = node.run().await.context("brain");
        if let Some(r) = recording {
            r.finish().context("the node's recording")?;
        }
        let summary = summary?;
        tracing::info!(?summary, "brain stopped");
        anyhow::Ok(())
    })
}
