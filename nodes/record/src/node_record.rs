//! A node recording what it publishes (its `record` parameter): the
//! recorder fed by the node's own tap, so that a node run by hand leaves an
//! MCAP file of its topics without a recorder process beside it.

use std::path::PathBuf;

use snn_nav_ros::Tap;
use snn_nav_ros::names::{RemapRule, resolve_remapped};
use snn_nav_world::WorldConfig;

use crate::file::RecordError;
use crate::recorder::{RecordOptions, RecordSummary, Recorder};

/// A node's recording in progress.
pub struct NodeRecording {
    recorder: Recorder,
}

impl NodeRecording {
    /// Starts recording into `path` for the node `namespace`/`name` with
    /// `remaps` (the view's topics are resolved as the node resolves
    /// names); `world` draws each episode's obstacles (the simulator's).
    /// Hand the tap to the node's `new_tapped`, then call
    /// [`NodeRecording::ready`]. `path` empty: no recording.
    pub fn start(
        path: &str,
        namespace: &str,
        name: &str,
        remaps: &[RemapRule],
        world: Option<WorldConfig>,
    ) -> Result<Option<(Self, Tap)>, RecordError> {
        if path.is_empty() {
            return Ok(None);
        }
        let opts = RecordOptions {
            path: Some(PathBuf::from(path)),
            live: None,
            world,
            cmd_vel_stamped: false,
            writer_init: None,
        };
        let resolve = |t: &str| resolve_remapped(t, namespace, name, remaps);
        let (recorder, tap) = Recorder::tapped(resolve, opts)?;
        Ok(Some((Self { recorder }, tap)))
    }

    /// The node's publishers exist.
    pub fn ready(&self) {
        self.recorder.ready();
        for r in self.recorder.refused() {
            tracing::debug!("recording: not recorded, a type it does not know: {r}");
        }
    }

    /// Writes what is still queued and closes the file, logging what it
    /// holds.
    pub fn finish(self) -> Result<RecordSummary, RecordError> {
        let s = self.recorder.finish()?;
        if let Some(p) = &s.path {
            tracing::info!("recorded {} messages into {}", s.messages, p.display());
        }
        Ok(s)
    }
}
