//! A recording read back into the experiment's results (the episodes,
//! their trajectories, the group weights over time), so that `snn-nav
//! figures --from RUN.mcap` draws what `--from RESULT.json` draws. A file
//! cut short (a killed run) is read up to its last whole chunk.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use snn_nav_experiment::{EpisodeRecord, ExperimentResult, PhaseResult, WeightSample};
use snn_nav_msgs::from_cdr;
use snn_nav_msgs::msg::{EpisodeEvent, GroupWeights};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_wire::episode::outcome_of_code;
use snn_nav_wire::odometry::planar_pose;
use snn_nav_wire::time::stamp_ns;

/// A recording could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file could not be read.
    #[error("reading the recording {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not an MCAP file, or broken before its first message.
    #[error("{path}: not a readable MCAP file: {message}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// mcap's message.
        message: String,
    },
    /// A message on a topic the results come from did not decode.
    #[error("{path}: message {index} on {topic} does not decode: {message}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// Its position among the file's messages.
        index: usize,
        /// The CDR error.
        message: String,
    },
    /// No episode events: nothing to draw.
    #[error("{0}: no episode events (topic .../episode) in the recording")]
    NoEpisodes(PathBuf),
}

/// What a recording gives back.
#[derive(Debug, Clone)]
pub struct Replayed {
    /// The experiment's results as recorded (no rasters or first-reward
    /// weight change: the brain publishes group counts and means only).
    pub result: ExperimentResult,
    /// Messages read, per topic.
    pub counts: BTreeMap<String, usize>,
    /// Why reading stopped early (a file cut short), if it did.
    pub truncated: Option<String>,
}

/// What the results are made of, in file order.
#[derive(Default)]
struct Heard {
    events: Vec<EpisodeEvent>,
    odom: Vec<(u64, [f32; 3])>,
    weights: Vec<(u64, GroupWeights)>,
}

/// Reads `path`; trajectories keep every `trajectory_every`-th control
/// period of `period_ns` (as the launcher's `record.trajectory_every`).
pub fn replay(path: &Path, trajectory_every: u32, period_ns: u64) -> Result<Replayed, ReplayError> {
    let bytes = std::fs::read(path).map_err(|source| ReplayError::Read {
        path: path.into(),
        source,
    })?;
    let stream =
        mcap::MessageStream::new_with_options(&bytes, mcap::read::Options::IgnoreEndMagic.into())
            .map_err(|e| ReplayError::Mcap {
            path: path.into(),
            message: e.to_string(),
        })?;
    let mut heard = Heard::default();
    let mut counts = BTreeMap::new();
    let mut truncated = None;
    let every = u64::from(trajectory_every.max(1));
    for (index, m) in stream.enumerate() {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                truncated = Some(e.to_string());
                break;
            }
        };
        let topic = m.channel.topic.as_str();
        *counts.entry(topic.to_string()).or_insert(0) += 1;
        let bad = |e: snn_nav_msgs::CdrError| ReplayError::Decode {
            path: path.into(),
            topic: topic.into(),
            index,
            message: e.to_string(),
        };
        let kind = topic.rsplit('/').next().unwrap_or("");
        match (kind, m.channel.schema.as_ref().map(|s| s.name.as_str())) {
            ("episode", Some("snn_nav_msgs/msg/EpisodeEvent")) => {
                heard.events.push(from_cdr(&m.data).map_err(bad)?);
            }
            ("odom", Some("nav_msgs/msg/Odometry")) => {
                let o: Odometry = from_cdr(&m.data).map_err(bad)?;
                let t = stamp_ns(&o.header);
                if period_ns > 0 && (t / period_ns).is_multiple_of(every) {
                    heard.odom.push((t, planar_pose(&o)));
                }
            }
            ("group_weights", Some("snn_nav_msgs/msg/GroupWeights")) => {
                let w: GroupWeights = from_cdr(&m.data).map_err(bad)?;
                heard.weights.push((stamp_ns(&w.header), w));
            }
            _ => {}
        }
    }
    if heard.events.is_empty() {
        return Err(ReplayError::NoEpisodes(path.into()));
    }
    heard.odom.sort_by_key(|o| o.0);
    heard.odom.dedup_by_key(|o| o.0);
    let phase = |label: &str| phase_result(&heard, label, period_ns, trajectory_every > 0);
    Ok(Replayed {
        result: ExperimentResult {
            controller: "snn".into(),
            train: phase("train"),
            test: phase("test"),
        },
        counts,
        truncated,
    })
}

/// One phase's episodes (start to end event, trajectory in between) and
/// weights, times from the phase's first start.
fn phase_result(h: &Heard, label: &str, period_ns: u64, trajectories: bool) -> PhaseResult {
    let mut events: Vec<&EpisodeEvent> = h.events.iter().filter(|e| e.phase == label).collect();
    events.sort_by_key(|e| (stamp_ns(&e.header), e.event != EpisodeEvent::STARTED));
    let mut episodes = Vec::new();
    let mut open: Option<u64> = None;
    let mut t0 = None;
    for e in events {
        let t = stamp_ns(&e.header);
        if e.event == EpisodeEvent::STARTED {
            t0.get_or_insert(t);
            open = Some(t);
            continue;
        }
        let start = open.take().unwrap_or(t);
        let trajectory = if trajectories {
            let lo = h.odom.partition_point(|o| o.0 < start);
            let hi = h.odom.partition_point(|o| o.0 < t);
            h.odom[lo..hi].iter().map(|o| o.1).collect()
        } else {
            Vec::new()
        };
        episodes.push((
            t,
            EpisodeRecord {
                episode: e.episode,
                scenario_seed: (e.scenario_seed != 0).then_some(e.scenario_seed),
                outcome: outcome_of_code(e.event),
                duration: e.duration,
                path_length: e.path_length,
                straight_line_distance: e.straight_line_distance,
                trajectory,
            },
        ));
    }
    let t0 = t0.unwrap_or(0);
    let end = episodes.last().map_or(t0, |e| e.0);
    let weights = h
        .weights
        .iter()
        .filter(|(t, _)| *t >= t0 && *t <= end)
        .map(|(t, w)| WeightSample {
            t: (t - t0) as f64 * 1e-9,
            groups: w
                .pre_groups
                .iter()
                .zip(&w.post_groups)
                .zip(&w.mean_weight)
                .map(|((a, b), m)| (a.clone(), b.clone(), *m))
                .collect(),
        })
        .collect();
    PhaseResult {
        sim_seconds: (end.saturating_sub(t0) + period_ns) as f64 * 1e-9,
        episodes: episodes.into_iter().map(|e| e.1).collect(),
        weights,
        raster: None,
        first_reward: None,
        held_periods: 0,
        stopped_periods: 0,
    }
}
