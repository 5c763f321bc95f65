//! The brain node: the spiking network behind ROS 2 topics.
//!
//! | topic (relative, remappable) | type | QoS | |
//! |---|---|---|---|
//! | `ultrasonic/left`, `ultrasonic/right` | `sensor_msgs/msg/Range` (Jazzy or Humble layout) | `sensor_qos` (best effort) | subscribed |
//! | `colour/left`, `colour/right` | `snn_nav_msgs/msg/ColourReading` | `sensor_qos` (best effort) | subscribed |
//! | `reward` | `snn_nav_msgs/msg/Reward` | reliable | subscribed |
//! | `~/phase` | `std_msgs/msg/String` (`train` / `test`) | reliable | subscribed |
//! | `cmd_vel` | `geometry_msgs/msg/Twist`, or `TwistStamped` (parameter `cmd_vel_type`) | reliable | published |
//! | `~/dopamine` | `std_msgs/msg/Float32` | reliable | published, every period |
//! | `~/spike_counts` | `snn_nav_msgs/msg/SpikeCounts` (motor groups) | sensor data | published, every period |
//! | `~/spike_raster` | `sensor_msgs/msg/Image` (`mono8`, a row per neuron, a column per period) | sensor data | published, every `spike_raster_period` (0: never) |
//! | `~/group_weights` | `snn_nav_msgs/msg/GroupWeights` | reliable | published every `group_weights_period` |
//!
//! Run as a process it also serves the ROS 2 parameter services
//! ([`BrainNode::serve_parameters`], `snn_nav_ros::params`).
//!
//! It uses only what a real robot has: range and colour readings, and a
//! reward signal (from the simulator's ground truth, or from the reward
//! node, which derives it from the same sensors).
//!
//! Bad input never reaches the network: a NaN or negative range, a NaN or
//! out-of-range intensity, a non-finite reward is dropped with a
//! rate-limited warning naming the topic. A sensor that goes silent for
//! `sensor_timeout` stops the robot and pauses the network (no dopamine
//! from stale data) until it returns. How the node paces itself is in
//! [`crate::lockstep`] and [`crate::realtime`].

use std::path::{Path, PathBuf};
use std::time::Duration;

use ros2_client::{Context, NodeOptions};
use snn_nav_brain::record::{Recorder, Records};
use snn_nav_brain::spike_image::SpikeImage;
use snn_nav_brain::{Action, Brain, Phase, SensorHold, SensorInput};
use snn_nav_config::decl::ParamValue;
use snn_nav_config::{BrainParams, BrainTimeMode, CmdVelType, LiveParams, Params};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::{Twist, TwistStamped};
use snn_nav_msgs::msg::{GroupWeights, Reward, SpikeCounts};
use snn_nav_msgs::sensor_msgs::Image;
use snn_nav_msgs::std_msgs::{Float32, String as RosString};
use snn_nav_persist::CheckpointStore;
use snn_nav_ros::clock::SimClock;
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::params::ParamHandle;
use snn_nav_ros::reader::Readers;
use snn_nav_ros::{Pub, PublishExt, RosNode, Tap, WarnThrottle, qos, warn_throttled};
use snn_nav_spiking::Network;
use snn_nav_wire::commands::{twist, twist_stamped};
use snn_nav_wire::inputs::{Dropped, Reading, subscribe_sensors};
use snn_nav_wire::reward::reward_value;
use snn_nav_wire::time::{header, stamp_ns};
use tokio::sync::{mpsc, oneshot};
use tracing::{info, warn};

use crate::state::{checkpoint_store, initial_brain, save_checkpoint, save_state};

/// Why the node stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum BrainNodeError {
    /// Creating the node or a topic failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// The brain refused its config or its state.
    #[error(transparent)]
    Brain(#[from] snn_nav_brain::BrainError),
    /// A state file or checkpoint could not be read, written or decoded.
    #[error("{}: {source}", path.display())]
    State {
        /// The file or directory.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// Publishing failed.
    #[error(transparent)]
    Publish(#[from] snn_nav_ros::PublishError),
    /// The parameters to serve are not the node's (or not valid).
    #[error(transparent)]
    Params(#[from] snn_nav_config::ConfigError),
}

impl BrainNodeError {
    /// A state file error at `path`.
    pub fn state(
        path: impl Into<PathBuf>,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Self::State {
            path: path.into(),
            source: Box::new(source),
        }
    }
}

/// Requests from whoever runs the node in-process.
#[derive(Debug)]
pub enum BrainControl {
    /// Switch phase; answered once applied (between two periods).
    SetPhase(Phase, oneshot::Sender<()>),
    /// Save the state file now; answered with the result.
    Save(oneshot::Sender<Result<(), String>>),
    /// A copy of the network, for observation (raster, weights).
    Snapshot(oneshot::Sender<Vec<u8>>),
    /// What the recorder collected so far (rasters, first-reward change).
    TakeRecords(oneshot::Sender<Records>),
    /// New parameters, accepted by the parameter services: the dynamic
    /// ones are applied between two periods.
    Reconfigure(Box<BrainParams>),
    /// Stop (saving the state file, if one is configured).
    Shutdown,
}

/// A handle to control a running brain node.
#[derive(Debug, Clone)]
pub struct BrainHandle {
    tx: mpsc::UnboundedSender<BrainControl>,
}

impl BrainHandle {
    /// Switches phase and waits until it is applied.
    pub async fn set_phase(&self, phase: Phase) -> bool {
        let (tx, rx) = oneshot::channel();
        self.tx.send(BrainControl::SetPhase(phase, tx)).is_ok() && rx.await.is_ok()
    }

    /// Saves the state file now.
    pub async fn save(&self) -> Result<(), String> {
        let (tx, rx) = oneshot::channel();
        self.tx
            .send(BrainControl::Save(tx))
            .map_err(|_| "brain node stopped".to_owned())?;
        rx.await.map_err(|_| "brain node stopped".to_owned())?
    }

    /// The network's encoded state now.
    pub async fn snapshot(&self) -> Option<Network> {
        let (tx, rx) = oneshot::channel();
        self.tx.send(BrainControl::Snapshot(tx)).ok()?;
        Network::decode(&rx.await.ok()?).ok()
    }

    /// What the recorder collected (the rasters at each phase start, the
    /// weight change at the first target reward).
    pub async fn take_records(&self) -> Option<Records> {
        let (tx, rx) = oneshot::channel();
        self.tx.send(BrainControl::TakeRecords(tx)).ok()?;
        rx.await.ok()
    }

    /// Asks the node to stop.
    pub fn shutdown(&self) -> bool {
        self.tx.send(BrainControl::Shutdown).is_ok()
    }
}

/// What the node did, returned when it stops.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BrainSummary {
    /// Periods run.
    pub ticks: u64,
    /// Commands re-sent for a repeated frame.
    pub repeats: u64,
    /// Messages dropped as invalid.
    pub dropped: u64,
    /// Periods skipped because a sensor was silent.
    pub paused: u64,
    /// Lockstep periods completed from held readings (lost messages).
    pub held: u64,
}

/// One part of a frame: a sensor reading, or the frame's reward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Part {
    /// Slots 0-3.
    Sensor(Reading),
    /// Slot [`REWARD_SLOT`]: value and cause code.
    Reward(f32, u8),
}

/// The slot of a frame's reward, after the four sensors.
pub(crate) const REWARD_SLOT: usize = 4;

/// What the node's loop takes from its subscriptions.
pub(crate) enum In {
    /// A part of the frame stamped `stamp`.
    Part {
        /// Stamp (ns).
        stamp: u64,
        /// Slot: 0-3 sensors, [`REWARD_SLOT`] reward.
        slot: usize,
        /// The part.
        part: Part,
    },
    /// A phase request on `~/phase`.
    Phase(String),
    /// A dropped message.
    Bad(Dropped),
}

/// The command publisher, of the type the robot's driver takes.
enum CmdPublisher {
    /// `geometry_msgs/msg/Twist`.
    Twist(Pub<Twist>),
    /// `geometry_msgs/msg/TwistStamped`, in `frame`.
    Stamped {
        /// The publisher.
        publisher: Pub<TwistStamped>,
        /// Frame id of the commands.
        frame: String,
    },
}

impl CmdPublisher {
    fn send(&self, a: Action, stamp: u64) -> Result<(), snn_nav_ros::PublishError> {
        match self {
            Self::Twist(p) => p.send("cmd_vel", twist(a)),
            Self::Stamped { publisher, frame } => {
                publisher.send("cmd_vel", twist_stamped(a, stamp, frame))
            }
        }
    }
}

struct Pubs {
    cmd: CmdPublisher,
    dopamine: Pub<Float32>,
    spikes: Pub<SpikeCounts>,
    weights: Pub<GroupWeights>,
    /// `~/spike_raster`, when `spike_raster_period` > 0.
    raster: Option<(SpikeImage, Pub<Image>)>,
}

/// The brain node, ready to [`run`](BrainNode::run).
pub struct BrainNode {
    pub(crate) params: BrainParams,
    node: RosNode,
    brain: Brain,
    pubs: Pubs,
    incoming: mpsc::Receiver<In>,
    rewards: mpsc::Receiver<In>,
    control: mpsc::UnboundedReceiver<BrainControl>,
    pub(crate) throttle: WarnThrottle,
    pub(crate) summary: BrainSummary,
    store: Option<CheckpointStore>,
    last_checkpoint_ns: u64,
    last_weights_ns: Option<u64>,
    motor_names: Vec<String>,
    recorder: Recorder,
    last_stamp: u64,
    pub(crate) hold: SensorHold,
    /// A sender of the control channel that does not keep it open, for
    /// the parameter server.
    control_tx: mpsc::WeakUnboundedSender<BrainControl>,
    params_handle: Option<ParamHandle<BrainParams>>,
    /// `/clock`, when `use_sim_time` (realtime).
    pub(crate) clock: Option<SimClock>,
}

impl BrainNode {
    /// Creates the node on `ctx`, loading its state if configured. Must be
    /// called inside a tokio runtime.
    pub fn new(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: BrainParams,
    ) -> Result<(Self, BrainHandle), BrainNodeError> {
        Self::new_tapped(ctx, namespace, name, remaps, params, None)
    }

    /// [`Self::new`], its publishers copying what they publish to `tap`
    /// (a recording in the same process).
    pub fn new_tapped(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: BrainParams,
        tap: Option<Tap>,
    ) -> Result<(Self, BrainHandle), BrainNodeError> {
        let store = checkpoint_store(&params);
        let mut brain = initial_brain(&params, store.as_ref())?;
        brain.set_phase(params.node.phase)?;

        let mut node = RosNode::new(ctx, namespace, name, remaps, NodeOptions::new())?;
        node.set_tap(tap);
        let (tx, incoming) = mpsc::channel(4096);
        // Rewards have a queue of their own, so that a flood of them cannot
        // crowd out the sensors.
        let (reward_tx, rewards) = mpsc::channel(4096);
        let mut readers = Readers::new();
        subscribe_sensors(
            &mut node,
            &mut readers,
            &tx,
            &params.node.sensor_qos,
            |r| match r {
                Ok(p) => In::Part {
                    stamp: p.stamp,
                    slot: p.slot,
                    part: Part::Sensor(p.reading),
                },
                Err(d) => In::Bad(d),
            },
        )?;
        let sub = node.subscription::<Reward>("reward", Reward::type_name(), qos::reliable())?;
        readers.add(sub, reward_tx, |r: Result<Reward, String>| {
            match r.map_err(|e| format!("undecodable: {e}")).and_then(|m| {
                reward_value(&m).map(|(value, cause)| (stamp_ns(&m.header), value, cause))
            }) {
                Ok((stamp, value, cause)) => In::Part {
                    stamp,
                    slot: REWARD_SLOT,
                    part: Part::Reward(value, cause),
                },
                Err(why) => In::Bad(Dropped {
                    topic: "reward",
                    why,
                }),
            }
        });
        let sub =
            node.subscription::<RosString>("~/phase", RosString::type_name(), qos::reliable())?;
        readers.add(sub, tx, |r: Result<RosString, String>| match r {
            Ok(m) => In::Phase(m.data),
            Err(e) => In::Bad(Dropped {
                topic: "~/phase",
                why: format!("undecodable: {e}"),
            }),
        });
        readers.spawn();

        let mut pubs = Pubs {
            cmd: match params.node.cmd_vel_type {
                CmdVelType::Twist => CmdPublisher::Twist(node.publisher(
                    "cmd_vel",
                    Twist::type_name(),
                    qos::reliable(),
                )?),
                CmdVelType::TwistStamped => CmdPublisher::Stamped {
                    publisher: node.publisher(
                        "cmd_vel",
                        TwistStamped::type_name(),
                        qos::reliable(),
                    )?,
                    frame: params.node.base_frame.clone(),
                },
            },
            dopamine: node.publisher("~/dopamine", Float32::type_name(), qos::reliable())?,
            spikes: node.publisher(
                "~/spike_counts",
                SpikeCounts::type_name(),
                qos::sensor_data(),
            )?,
            weights: node.publisher(
                "~/group_weights",
                GroupWeights::type_name(),
                qos::reliable(),
            )?,
            raster: None,
        };
        if params.node.spike_raster_period > 0.0 {
            let window_ms = (params.node.spike_raster_period * 1e3).round() as u64;
            let bin_ms = u64::from(params.brain.encoding.period_ms);
            let image = SpikeImage::new(brain.network(), window_ms, bin_ms);
            let p = node.publisher("~/spike_raster", Image::type_name(), qos::sensor_data())?;
            pubs.raster = Some((image, p));
        }
        let mut recorder = Recorder::new(
            params.node.record_raster_seconds,
            params.node.control_period,
        );
        recorder.phase_started(&mut brain, 0.0);
        let (ctl_tx, control) = mpsc::unbounded_channel();
        let g = &params.brain.groups;
        let motor_names = vec![g.motor_left.clone(), g.motor_right.clone()];
        let hold = SensorHold::new(params.brain.encoding.hold_periods);
        let clock = params
            .node
            .use_sim_time
            .then(|| SimClock::subscribe(&mut node))
            .transpose()?;
        Ok((
            Self {
                hold,
                params,
                node,
                brain,
                pubs,
                incoming,
                rewards,
                control,
                throttle: WarnThrottle::new(Duration::from_secs(1)),
                summary: BrainSummary::default(),
                store,
                last_checkpoint_ns: 0,
                last_weights_ns: None,
                motor_names,
                recorder,
                last_stamp: 0,
                control_tx: ctl_tx.downgrade(),
                params_handle: None,
                clock,
            },
            BrainHandle { tx: ctl_tx },
        ))
    }

    /// Serves the ROS 2 parameter services (see [`snn_nav_ros::params`])
    /// over `tree`, the merged parameters the node was loaded from; an
    /// accepted change of a dynamic parameter (phase, decoding,
    /// exploration, `learning.reward_scale`) is applied between two
    /// periods.
    pub fn serve_parameters(mut self, tree: Params) -> Result<Self, BrainNodeError> {
        let live = LiveParams::<BrainParams>::new(tree)?;
        let tx = self.control_tx.clone();
        let handle = snn_nav_ros::params::serve(&mut self.node, live, move |p: &BrainParams| {
            if let Some(tx) = tx.upgrade() {
                let _ = tx.send(BrainControl::Reconfigure(Box::new(p.clone())));
            }
        })?;
        self.params_handle = Some(handle);
        Ok(self)
    }

    /// Runs until [`BrainControl::Shutdown`] or the handle is dropped, then
    /// saves the state file if one is configured.
    pub async fn run(mut self) -> Result<BrainSummary, BrainNodeError> {
        info!(
            node = %snn_nav_ros::names::fully_qualified(self.node.namespace(), self.node.name()),
            mode = ?self.params.node.time_mode,
            phase = %self.brain.phase(),
            "brain running"
        );
        let result = match self.params.node.time_mode {
            BrainTimeMode::Lockstep => self.run_lockstep().await,
            BrainTimeMode::Realtime => self.run_realtime().await,
        };
        self.save_on_exit()?;
        result.map(|()| self.summary)
    }

    fn save_on_exit(&mut self) -> Result<(), BrainNodeError> {
        if !self.params.node.state_file.is_empty() {
            save_state(
                Path::new(&self.params.node.state_file),
                &self.params,
                self.brain.network(),
            )?;
            info!(path = %self.params.node.state_file, "saved network state");
        }
        if let Some(store) = &self.store {
            save_checkpoint(store, self.brain.network())?;
        }
        Ok(())
    }

    /// The next control request, or else the next message from the sensor
    /// or the reward queue (sensors first when both are ready).
    pub(crate) async fn next(&mut self) -> Option<Next> {
        // Control requests first: they are rare, and must not wait behind
        // a stream of readings.
        tokio::select! {
            biased;
            c = self.control.recv() => Some(Next::Control(c)),
            Some(m) = self.incoming.recv() => Some(Next::In(m)),
            Some(m) = self.rewards.recv() => Some(Next::In(m)),
            else => None,
        }
    }

    /// Handles a control request; returns false on shutdown.
    pub(crate) fn control(&mut self, c: Option<BrainControl>) -> Result<bool, BrainNodeError> {
        match c {
            Some(BrainControl::SetPhase(p, ack)) => {
                self.switch_phase(p)?;
                let _ = ack.send(());
                Ok(true)
            }
            Some(BrainControl::TakeRecords(ack)) => {
                let _ = ack.send(self.recorder.take(&mut self.brain));
                Ok(true)
            }
            Some(BrainControl::Save(ack)) => {
                let r = if self.params.node.state_file.is_empty() {
                    Err("no state_file configured".to_owned())
                } else {
                    save_state(
                        Path::new(&self.params.node.state_file),
                        &self.params,
                        self.brain.network(),
                    )
                    .map_err(|e| e.to_string())
                };
                let _ = ack.send(r);
                Ok(true)
            }
            Some(BrainControl::Snapshot(ack)) => {
                let _ = ack.send(self.brain.network().encode());
                Ok(true)
            }
            Some(BrainControl::Reconfigure(p)) => {
                self.brain.retune(&p.brain)?;
                let phase = p.node.phase;
                let changed = phase != self.params.node.phase;
                self.params = *p;
                if changed && phase != self.brain.phase() {
                    self.apply_phase(phase)?;
                }
                info!("parameters applied");
                Ok(true)
            }
            Some(BrainControl::Shutdown) | None => Ok(false),
        }
    }

    /// Handles what is not a frame part: a dropped message or a phase
    /// request.
    pub(crate) fn other_input(&mut self, m: In) -> Result<(), BrainNodeError> {
        match m {
            In::Bad(Dropped { topic, why }) => {
                self.summary.dropped += 1;
                warn_throttled!(self.throttle, topic, "{topic}: dropped ({why})");
            }
            In::Phase(text) => match text.parse::<Phase>() {
                Ok(p) => self.switch_phase(p)?,
                Err(e) => {
                    self.summary.dropped += 1;
                    warn_throttled!(self.throttle, "~/phase", "~/phase: {e}");
                }
            },
            In::Part { .. } => {}
        }
        Ok(())
    }

    /// Switches phase (a request on `~/phase` or through the handle) and
    /// records it as the `phase` parameter.
    fn switch_phase(&mut self, p: Phase) -> Result<(), BrainNodeError> {
        self.apply_phase(p)?;
        self.params.node.phase = p;
        if let Some(h) = &self.params_handle
            && let Err(e) = h.note("phase", ParamValue::String(p.to_string()))
        {
            warn!("parameter phase: {e}");
        }
        Ok(())
    }

    fn apply_phase(&mut self, p: Phase) -> Result<(), BrainNodeError> {
        self.brain.set_phase(p)?;
        let t = self.last_stamp as f64 * 1e-9;
        self.recorder.phase_started(&mut self.brain, t);
        info!(phase = %p, "phase switched");
        Ok(())
    }

    /// Publishes a command; a `TwistStamped` carries the stamp of the
    /// frame it answers (the last one ticked).
    pub(crate) fn publish_cmd(&self, a: Action) -> Result<(), BrainNodeError> {
        Ok(self.pubs.cmd.send(a, self.last_stamp)?)
    }

    /// Stops the robot (a silent sensor): a zero command, nothing learned.
    pub(crate) fn stop(&mut self) -> Result<(), BrainNodeError> {
        self.summary.paused += 1;
        self.publish_cmd(Action::default())
    }

    /// One period on complete input, then its outputs.
    pub(crate) fn tick(
        &mut self,
        stamp: u64,
        input: &SensorInput,
        (reward, cause): (f32, u8),
    ) -> Result<Action, BrainNodeError> {
        self.last_stamp = stamp;
        let t = stamp as f64 * 1e-9;
        self.recorder
            .before_tick(&self.brain, cause == Reward::TARGET_REACHED, t);
        let action = self.brain.tick(input, reward)?;
        self.recorder.after_tick(&mut self.brain);
        self.publish_raster(stamp)?;
        self.summary.ticks += 1;
        self.publish_cmd(action)?;
        self.publish_outputs(stamp)?;
        if let Some(store) = &self.store {
            let interval = (self.params.node.checkpoint.interval * 1e9) as u64;
            if stamp >= self.last_checkpoint_ns + interval {
                self.last_checkpoint_ns = stamp;
                save_checkpoint(store, self.brain.network())?;
            }
        }
        Ok(action)
    }

    /// The period's dopamine and motor spike counts, and the group weights
    /// when they are due.
    fn publish_outputs(&mut self, stamp: u64) -> Result<(), BrainNodeError> {
        let header = header(stamp, "");
        self.pubs.dopamine.send(
            "~/dopamine",
            Float32 {
                data: self.brain.network().dopamine() as f32,
            },
        )?;
        let counts = self.brain.last_motor_counts();
        self.pubs.spikes.send(
            "~/spike_counts",
            SpikeCounts {
                header: header.clone(),
                groups: self.motor_names.clone(),
                counts: counts
                    .iter()
                    .map(|&c| c.min(u64::from(u32::MAX)) as u32)
                    .collect(),
                neurons: Vec::new(),
                window: f64::from(self.params.brain.encoding.period_ms) * 1e-3,
            },
        )?;
        let period_ns = (self.params.node.group_weights_period * 1e9) as u64;
        if self.last_weights_ns.is_none_or(|t| stamp >= t + period_ns) {
            self.last_weights_ns = Some(stamp);
            let gw = self.brain.group_weights();
            self.pubs.weights.send(
                "~/group_weights",
                GroupWeights {
                    header,
                    pre_groups: gw.iter().map(|g| g.0.clone()).collect(),
                    post_groups: gw.iter().map(|g| g.1.clone()).collect(),
                    mean_weight: gw.iter().map(|g| g.2).collect(),
                },
            )?;
        }
        Ok(())
    }

    /// The spike raster image, when its window ended.
    fn publish_raster(&mut self, stamp: u64) -> Result<(), BrainNodeError> {
        let Some((image, publisher)) = &mut self.pubs.raster else {
            return Ok(());
        };
        let Some(img) = image.after_tick(self.brain.network_mut()) else {
            return Ok(());
        };
        publisher.send(
            "~/spike_raster",
            Image {
                header: header(stamp, ""),
                height: img.height,
                width: img.width,
                encoding: "mono8".into(),
                is_bigendian: 0,
                step: img.width,
                data: img.pixels,
            },
        )?;
        Ok(())
    }

    /// Warns (rate-limited) that the robot stopped for a silent sensor.
    pub(crate) fn warn_silent(&mut self, what: &str) {
        warn_throttled!(
            self.throttle,
            "silent",
            "{what}: robot stopped, learning paused"
        );
    }

    /// Logs that the sensors are back.
    pub(crate) fn resumed() {
        info!("sensors back: resuming");
    }

    /// Warns once that a sensor is silent (realtime).
    pub(crate) fn warn_once(message: &str) {
        warn!("{message}");
    }
}

/// What the loop takes next: a message, or a control request.
pub(crate) enum Next {
    /// A message from a subscription.
    In(In),
    /// A control request (`None`: every handle dropped).
    Control(Option<BrainControl>),
}
