//! The reward node's loop. With `use_sim_time` (realtime) it judges once
//! per `control_period` of `/clock` time and stamps each reward with the
//! `/clock` time it was judged at.

use std::time::{Duration, Instant};

use ros2_client::{Context, NodeOptions};
use snn_nav_config::{LiveParams, Params, RewardParams, RewardTimeMode};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::msg::Reward;
use snn_nav_reward::{RewardConfigError, SensorJudge};
use snn_nav_ros::clock::SimClock;
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::reader::Readers;
use snn_nav_ros::{Pub, PublishExt, RosNode, WarnThrottle, qos, warn_throttled};
use snn_nav_wire::FrameAssembler;
use snn_nav_wire::assemble::all_parts;
use snn_nav_wire::inputs::{
    Dropped, Reading, SensorPart, sensor_input, sensor_view, subscribe_sensors,
};
use snn_nav_wire::reward::reward_message;
use tokio::sync::mpsc;
use tracing::{info, warn};

/// Why the node cannot run.
#[derive(Debug, thiserror::Error)]
pub enum RewardNodeError {
    /// The rule refused its parameters.
    #[error("parameter `rule.{}`: {}", .0.field, .0.message)]
    Rule(#[source] RewardConfigError),
    /// Creating the node or a topic failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// Publishing failed.
    #[error(transparent)]
    Publish(#[from] snn_nav_ros::PublishError),
    /// The parameters to serve are not the node's (or not valid).
    #[error(transparent)]
    Params(#[from] snn_nav_config::ConfigError),
}

/// The reward node, ready to run.
pub struct RewardNode {
    params: RewardParams,
    judge: SensorJudge,
    publisher: Pub<Reward>,
    incoming: mpsc::Receiver<Result<SensorPart, Dropped>>,
    throttle: WarnThrottle,
    clock: Option<SimClock>,
    node: RosNode,
    first_stamp: Option<u64>,
    reach_warned: bool,
}

/// Seconds of readings after which a threshold never met is reported.
const REACH_WATCH_S: f64 = 60.0;

impl RewardNode {
    /// Creates the node on `ctx`; must be called inside a tokio runtime.
    pub fn new(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: RewardParams,
    ) -> Result<Self, RewardNodeError> {
        let judge = SensorJudge::new(params.rule.clone()).map_err(RewardNodeError::Rule)?;
        let mut node = RosNode::new(ctx, namespace, name, remaps, NodeOptions::new())?;
        let (tx, incoming) = mpsc::channel(1024);
        let mut readers = Readers::new();
        subscribe_sensors(&mut node, &mut readers, &tx, &params.sensor_qos, |r| r)?;
        readers.spawn();
        let publisher = node.publisher("reward", Reward::type_name(), qos::reliable())?;
        let clock = params
            .use_sim_time
            .then(|| SimClock::subscribe(&mut node))
            .transpose()?;
        Ok(Self {
            params,
            judge,
            publisher,
            incoming,
            throttle: WarnThrottle::new(Duration::from_secs(1)),
            clock,
            node,
            first_stamp: None,
            reach_warned: false,
        })
    }

    /// Serves the ROS 2 parameter services (see [`snn_nav_ros::params`])
    /// over `tree`, the merged parameters the node was loaded from. The
    /// reward node has no dynamic parameter: every set is refused as
    /// read-only, and nothing reaches the loop.
    pub fn serve_parameters(mut self, tree: Params) -> Result<Self, RewardNodeError> {
        let live = LiveParams::<RewardParams>::new(tree)?;
        // The server's task holds what it needs; no handle is kept.
        snn_nav_ros::params::serve(&mut self.node, live, |_: &RewardParams| {})?;
        Ok(self)
    }

    fn publish(&mut self, stamp: u64, readings: &[Reading; 4]) -> Result<(), RewardNodeError> {
        let Some(input) = sensor_input(readings) else {
            return Ok(());
        };
        let r = self.judge.judge(&sensor_view(&input));
        self.watch_reaching(stamp);
        let msg = reward_message(stamp, &self.params.frame_id, &r);
        Ok(self.publisher.send("reward", msg)?)
    }

    /// Warns once when a minute of readings (by their stamps) gave no
    /// reward for reaching although the target was in view: a threshold
    /// this robot's sensors never read teaches nothing, silently.
    fn watch_reaching(&mut self, stamp: u64) {
        let Some(first) = self.first_stamp else {
            self.first_stamp = Some(stamp);
            return;
        };
        let seconds = stamp.saturating_sub(first) as f64 * 1e-9;
        if self.reach_warned || seconds < REACH_WATCH_S {
            return;
        }
        self.reach_warned = true;
        let st = self.judge.reach_stats();
        if let Some(w) = st.unreached_warning(self.params.rule.reached_intensity, seconds) {
            warn!("{w}");
        }
    }

    /// Runs until `shutdown` resolves.
    pub async fn run(
        mut self,
        shutdown: impl std::future::Future<Output = ()>,
    ) -> Result<(), RewardNodeError> {
        info!(mode = ?self.params.time_mode, "reward node running");
        tokio::pin!(shutdown);
        let mut frames = FrameAssembler::<Reading, 4>::new(16);
        let mut latest: [Option<(Instant, Reading, u64)>; 4] = [None; 4];
        let period = Duration::from_secs_f64(self.params.control_period);
        let timeout = Duration::from_secs_f64(self.params.sensor_timeout);
        let mut wall = tokio::time::interval(period);
        let mut sim = self.clock.clone().map(|c| c.ticker(period));
        let realtime = self.params.time_mode == RewardTimeMode::Realtime;
        loop {
            tokio::select! {
                _ = &mut shutdown => return Ok(()),
                m = self.incoming.recv() => {
                    let Some(m) = m else { return Ok(()) };
                    match m {
                        Err(Dropped { topic, why }) => {
                            warn_throttled!(self.throttle, topic, "{topic}: dropped ({why})");
                        }
                        Ok(SensorPart { stamp, slot, reading }) => {
                            if realtime {
                                latest[slot] = Some((Instant::now(), reading, stamp));
                            } else if let Some(parts) = frames.add(stamp, slot, reading).and_then(all_parts) {
                                self.publish(stamp, &parts)?;
                            }
                        }
                    }
                }
                sim_ns = async {
                    match &mut sim {
                        Some(t) => Some(t.tick().await),
                        None => {
                            wall.tick().await;
                            None
                        }
                    }
                }, if realtime => {
                    let now = Instant::now();
                    if latest.iter().all(|l| l.is_some_and(|(t, _, _)| now.duration_since(t) <= timeout)) {
                        let parts = latest.map(|l| l.expect("checked").1);
                        let stamp = sim_ns.unwrap_or_else(|| {
                            latest.iter().filter_map(|l| l.map(|x| x.2)).max().unwrap_or(0)
                        });
                        self.publish(stamp, &parts)?;
                    }
                }
            }
        }
    }
}
