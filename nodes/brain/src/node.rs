//! The brain node: the spiking network behind ROS 2 topics.
//!
//! | topic (relative, remappable) | type | QoS | |
//! |---|---|---|---|
//! | `ultrasonic/left`, `ultrasonic/right` | `sensor_msgs/msg/Range` | sensor data | subscribed |
//! | `colour/left`, `colour/right` | `snn_nav_msgs/msg/ColourReading` | sensor data | subscribed |
//! | `reward` | `snn_nav_msgs/msg/Reward` | reliable | subscribed |
//! | `~/phase` | `std_msgs/msg/String` (`train` / `test`) | reliable | subscribed |
//! | `cmd_vel` | `geometry_msgs/msg/Twist` | reliable | published |
//! | `~/dopamine` | `std_msgs/msg/Float32` | reliable | published, every period |
//! | `~/spike_counts` | `snn_nav_msgs/msg/SpikeCounts` (motor groups) | sensor data | published, every period |
//! | `~/group_weights` | `snn_nav_msgs/msg/GroupWeights` | reliable | published every `group_weights_period` |
//!
//! It uses only what a real robot has: range and colour readings, and a
//! reward signal (from the simulator's ground truth, or from the reward
//! node, which derives it from the same sensors).
//!
//! Bad input never reaches the network: a NaN or negative range, a NaN or
//! out-of-range intensity, a non-finite reward is dropped with a
//! rate-limited warning naming the topic. A sensor that goes silent for
//! `sensor_timeout` stops the robot and pauses the network (no dopamine
//! from stale data) until it returns.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ros2_client::{Context, NodeOptions, Publisher};
use snn_nav_brain::record::{Recorder, Records};
use snn_nav_brain::{Action, Brain, ColourSample, Filled, Phase, SensorHold, SensorInput};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::{Twist, Vector3};
use snn_nav_msgs::msg::{ColourReading, GroupWeights, Reward, SpikeCounts};
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{Float32, Header, String as RosString};
use snn_nav_persist::CheckpointStore;
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::reader::spawn_reader;
use snn_nav_ros::{PublishExt, RosNode, WarnThrottle, qos, warn_throttled};
use snn_nav_spiking::{Network, NetworkConfig};
use tokio::sync::{mpsc, oneshot};
use tracing::{info, warn};

use crate::params::{BrainParams, BrainTimeMode};

/// Envelope kind of the brain's state files.
pub const STATE_KIND: &str = "snn-nav/brain-network";
/// Envelope version of the brain's state files.
pub const STATE_VERSION: u32 = 1;

/// Why the node stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum BrainNodeError {
    /// Creating the node or a topic failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// The brain refused its config or its state.
    #[error(transparent)]
    Brain(#[from] snn_nav_brain::BrainError),
    /// A state file could not be read, written or decoded.
    #[error("{path}: {message}")]
    State {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Publishing failed.
    #[error(transparent)]
    Publish(#[from] snn_nav_ros::PublishError),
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

#[derive(Debug, Clone, Copy)]
enum Part {
    Range(usize, f32),
    Colour(usize, ColourSample),
    Reward(f32, u8),
}

enum In {
    Part { stamp: u64, part: Part },
    Phase(String),
    Bad { topic: &'static str, why: String },
}

#[derive(Debug, Default, Clone, Copy)]
struct Partial {
    range: [Option<f32>; 2],
    colour: [Option<ColourSample>; 2],
    reward: Option<(f32, u8)>,
    first_seen: Option<Instant>,
    /// The grace passed and the held readings could not complete it.
    hold_tried: bool,
}

impl Partial {
    fn add(&mut self, p: Part) {
        self.first_seen.get_or_insert_with(Instant::now);
        match p {
            Part::Range(s, r) => self.range[s] = Some(r),
            Part::Colour(s, c) => self.colour[s] = Some(c),
            Part::Reward(r, c) => self.reward = Some((r, c)),
        }
    }

    /// When this frame stops waiting: `grace` after its first part for a
    /// completion from held readings, then `timeout` for giving up.
    fn deadline(&self, grace: Duration, timeout: Duration) -> Option<Instant> {
        let wait = if self.hold_tried {
            timeout
        } else {
            grace.min(timeout)
        };
        self.first_seen.map(|t| t + wait)
    }

    /// The reward part, or none needed.
    fn reward_part(&self, need_reward: bool) -> Option<(f32, u8)> {
        match (self.reward, need_reward) {
            (Some(r), _) => Some(r),
            (None, false) => Some((0.0, Reward::NONE)),
            (None, true) => None,
        }
    }

    fn complete(&self, need_reward: bool) -> Option<(SensorInput, (f32, u8))> {
        let [Some(r0), Some(r1)] = self.range else {
            return None;
        };
        let [Some(c0), Some(c1)] = self.colour else {
            return None;
        };
        let reward = match (self.reward, need_reward) {
            (Some(r), _) => r,
            (None, false) => (0.0, Reward::NONE),
            (None, true) => return None,
        };
        Some((
            SensorInput {
                range: [r0, r1],
                colour: [c0, c1],
            },
            reward,
        ))
    }
}

struct Pubs {
    cmd: Publisher<Twist>,
    dopamine: Publisher<Float32>,
    spikes: Publisher<SpikeCounts>,
    weights: Publisher<GroupWeights>,
}

/// The brain node, ready to [`run`](BrainNode::run).
pub struct BrainNode {
    params: BrainParams,
    node: RosNode,
    brain: Brain,
    pubs: Pubs,
    incoming: mpsc::Receiver<In>,
    rewards: mpsc::Receiver<In>,
    control: mpsc::UnboundedReceiver<BrainControl>,
    throttle: WarnThrottle,
    summary: BrainSummary,
    store: Option<CheckpointStore>,
    last_checkpoint_ns: u64,
    last_weights_ns: Option<u64>,
    motor_names: Vec<String>,
    recorder: Recorder,
    last_stamp: u64,
    hold: SensorHold,
}

/// Checks a range reading; REP-117 allows ±inf, nothing else non-finite or
/// negative.
pub fn check_range(r: &Range) -> Result<f32, String> {
    let x = r.range;
    if x.is_nan() {
        Err("range is NaN".into())
    } else if x.is_finite() && x < 0.0 {
        Err(format!("negative range {x} m"))
    } else {
        Ok(x)
    }
}

/// Checks a colour reading.
pub fn check_colour(c: &ColourReading) -> Result<ColourSample, String> {
    let k = &c.colour;
    for (name, v) in [("r", k.r), ("g", k.g), ("b", k.b), ("a", k.a)] {
        if !v.is_finite() {
            return Err(format!("colour.{name} is {v}"));
        }
    }
    if !(c.intensity.is_finite() && (0.0..=1.0).contains(&c.intensity)) {
        return Err(format!("intensity {} outside [0, 1]", c.intensity));
    }
    Ok(ColourSample {
        r: k.r,
        g: k.g,
        b: k.b,
        a: k.a,
        intensity: c.intensity,
    })
}

fn stamp_ns(h: &Header) -> u64 {
    (h.stamp.sec.max(0) as u64) * 1_000_000_000 + u64::from(h.stamp.nanosec.min(999_999_999))
}

fn twist(a: Action) -> Twist {
    Twist {
        linear: Vector3 {
            x: a.linear,
            y: 0.0,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: a.angular,
        },
    }
}

/// Loads the brain's network from a sealed state file; a network of
/// another shape than `cfg` is refused.
pub fn load_state(path: &Path, cfg: &NetworkConfig) -> Result<Network, BrainNodeError> {
    let payload = snn_nav_persist::load(path, STATE_KIND, STATE_VERSION).map_err(|e| {
        BrainNodeError::State {
            path: path.to_owned(),
            message: e.to_string(),
        }
    })?;
    decode_network(path, &payload, cfg)
}

fn decode_network(
    path: &Path,
    payload: &[u8],
    cfg: &NetworkConfig,
) -> Result<Network, BrainNodeError> {
    Network::decode_matching(payload, cfg).map_err(|e| BrainNodeError::State {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// Saves the brain's network to a sealed state file, atomically.
pub fn save_state(path: &Path, net: &Network) -> Result<(), BrainNodeError> {
    snn_nav_persist::save(path, STATE_KIND, STATE_VERSION, &net.encode()).map_err(|e| {
        BrainNodeError::State {
            path: path.to_owned(),
            message: e.to_string(),
        }
    })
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
        let cfg = params.brain_config();
        let store = (!params.checkpoint.dir.is_empty()).then(|| {
            CheckpointStore::new(
                &params.checkpoint.dir,
                "brain",
                STATE_KIND,
                STATE_VERSION,
                params.checkpoint.keep,
            )
        });
        let state = Path::new(&params.state_file);
        let mut brain = if !params.state_file.is_empty() && state.exists() {
            let net = load_state(state, &cfg.network)?;
            info!(path = %state.display(), "loaded network state");
            Brain::with_network(cfg, net, params.seed)?
        } else if let Some(loaded) = store
            .as_ref()
            .map(|s| s.load_latest())
            .transpose()
            .map_err(|e| BrainNodeError::State {
                path: PathBuf::from(&params.checkpoint.dir),
                message: e.to_string(),
            })?
            .flatten()
        {
            for (p, e) in &loaded.skipped {
                warn!(path = %p.display(), "skipped a bad checkpoint: {e}");
            }
            let net = decode_network(&loaded.path, &loaded.payload, &cfg.network)?;
            info!(path = %loaded.path.display(), "resumed from checkpoint");
            Brain::with_network(cfg, net, params.seed)?
        } else {
            Brain::new(cfg, params.seed)?
        };
        brain.set_phase(params.phase)?;

        let mut node = RosNode::new(ctx, namespace, name, remaps, NodeOptions::new())?;
        let (tx, incoming) = mpsc::channel(4096);
        // Rewards have a queue of their own, so that a flood of them cannot
        // crowd out the sensors.
        let (reward_tx, rewards) = mpsc::channel(4096);
        let sensor = qos::sensor_data();
        for (side, topic) in [(0usize, "ultrasonic/left"), (1, "ultrasonic/right")] {
            let sub = node.subscription::<Range>(topic, Range::type_name(), sensor.clone())?;
            spawn_reader_checked(sub, topic, tx.clone(), move |m: Range| {
                check_range(&m).map(|r| In::Part {
                    stamp: stamp_ns(&m.header),
                    part: Part::Range(side, r),
                })
            });
        }
        for (side, topic) in [(0usize, "colour/left"), (1, "colour/right")] {
            let sub = node.subscription::<ColourReading>(
                topic,
                ColourReading::type_name(),
                sensor.clone(),
            )?;
            spawn_reader_checked(sub, topic, tx.clone(), move |m: ColourReading| {
                check_colour(&m).map(|c| In::Part {
                    stamp: stamp_ns(&m.header),
                    part: Part::Colour(side, c),
                })
            });
        }
        let sub = node.subscription::<Reward>("reward", Reward::type_name(), qos::reliable())?;
        spawn_reader_checked(sub, "reward", reward_tx, |m: Reward| {
            if m.reward.is_finite() {
                Ok(In::Part {
                    stamp: stamp_ns(&m.header),
                    part: Part::Reward(m.reward, m.cause),
                })
            } else {
                Err(format!("non-finite reward {}", m.reward))
            }
        });
        let sub =
            node.subscription::<RosString>("~/phase", RosString::type_name(), qos::reliable())?;
        spawn_reader_checked(sub, "~/phase", tx, |m: RosString| Ok(In::Phase(m.data)));

        let pubs = Pubs {
            cmd: node.publisher("cmd_vel", Twist::type_name(), qos::reliable())?,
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
        };
        let mut recorder = Recorder::new(params.record_raster_seconds, params.control_period);
        recorder.phase_started(&mut brain, 0.0);
        let (ctl_tx, control) = mpsc::unbounded_channel();
        let g = &params.groups;
        let motor_names = vec![g.motor_left.clone(), g.motor_right.clone()];
        let hold = SensorHold::new(params.encoding.hold_periods);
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
            },
            BrainHandle { tx: ctl_tx },
        ))
    }

    /// Runs until [`BrainControl::Shutdown`] or the handle is dropped, then
    /// saves the state file if one is configured.
    pub async fn run(mut self) -> Result<BrainSummary, BrainNodeError> {
        info!(
            node = %format!("{}/{}", self.node.namespace(), self.node.name()),
            mode = ?self.params.time_mode,
            phase = %self.brain.phase(),
            "brain running"
        );
        let result = match self.params.time_mode {
            BrainTimeMode::Lockstep => self.run_lockstep().await,
            BrainTimeMode::Realtime => self.run_realtime().await,
        };
        self.save_on_exit()?;
        result.map(|()| self.summary)
    }

    fn save_on_exit(&mut self) -> Result<(), BrainNodeError> {
        if !self.params.state_file.is_empty() {
            save_state(Path::new(&self.params.state_file), self.brain.network())?;
            info!(path = %self.params.state_file, "saved network state");
        }
        if let Some(store) = &self.store {
            store
                .save(&self.brain.network().encode())
                .map_err(|e| BrainNodeError::State {
                    path: store.dir().to_owned(),
                    message: e.to_string(),
                })?;
        }
        Ok(())
    }

    /// Handles a control request; returns false on shutdown.
    fn control(&mut self, c: Option<BrainControl>) -> Result<bool, BrainNodeError> {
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
                let r = if self.params.state_file.is_empty() {
                    Err("no state_file configured".to_owned())
                } else {
                    save_state(Path::new(&self.params.state_file), self.brain.network())
                        .map_err(|e| e.to_string())
                };
                let _ = ack.send(r);
                Ok(true)
            }
            Some(BrainControl::Snapshot(ack)) => {
                let _ = ack.send(self.brain.network().encode());
                Ok(true)
            }
            Some(BrainControl::Shutdown) | None => Ok(false),
        }
    }

    fn publish_cmd(&self, a: Action) -> Result<(), BrainNodeError> {
        Ok(self.pubs.cmd.send("cmd_vel", twist(a))?)
    }

    /// One period on complete input, then its outputs.
    fn tick(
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
        self.summary.ticks += 1;
        self.publish_cmd(action)?;
        let header = Header {
            stamp: snn_nav_msgs::builtin_interfaces::Time {
                sec: (stamp / 1_000_000_000).min(i32::MAX as u64) as i32,
                nanosec: (stamp % 1_000_000_000) as u32,
            },
            frame_id: String::new(),
        };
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
                window: f64::from(self.params.encoding.period_ms) * 1e-3,
            },
        )?;
        let period_ns = (self.params.group_weights_period * 1e9) as u64;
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
        if let Some(store) = &self.store {
            let interval = (self.params.checkpoint.interval * 1e9) as u64;
            if stamp >= self.last_checkpoint_ns + interval {
                self.last_checkpoint_ns = stamp;
                store
                    .save(&self.brain.network().encode())
                    .map_err(|e| BrainNodeError::State {
                        path: store.dir().to_owned(),
                        message: e.to_string(),
                    })?;
            }
        }
        Ok(action)
    }

    fn switch_phase(&mut self, p: Phase) -> Result<(), BrainNodeError> {
        self.brain.set_phase(p)?;
        let t = self.last_stamp as f64 * 1e-9;
        self.recorder.phase_started(&mut self.brain, t);
        info!(phase = %p, "phase switched");
        Ok(())
    }

    fn phase_message(&mut self, text: &str) -> Result<(), BrainNodeError> {
        match text.parse::<Phase>() {
            Ok(p) => self.switch_phase(p)?,
            Err(e) => {
                self.summary.dropped += 1;
                warn_throttled!(self.throttle, "~/phase", "~/phase: {e}");
            }
        }
        Ok(())
    }

    async fn run_lockstep(&mut self) -> Result<(), BrainNodeError> {
        let timeout = Duration::from_secs_f64(self.params.sensor_timeout);
        let grace = Duration::from_secs_f64(self.params.lockstep_grace);
        let need_reward = self.params.require_reward;
        let mut pending: BTreeMap<u64, Partial> = BTreeMap::new();
        let mut last: Option<(u64, Action)> = None;
        let mut repeat: Partial = Partial::default();
        let mut stopped_for: Option<u64> = None;
        loop {
            let deadline = pending
                .values()
                .filter_map(|p| p.deadline(grace, timeout))
                .min();
            tokio::select! {
                m = next_in(&mut self.incoming, &mut self.rewards) => {
                    let Some(m) = m else { return Ok(()) };
                    match m {
                        In::Bad { topic, why } => {
                            self.summary.dropped += 1;
                            warn_throttled!(self.throttle, topic, "{topic}: dropped ({why})");
                        }
                        In::Phase(p) => self.phase_message(&p)?,
                        In::Part { stamp, part } => {
                            if let Some((t, action)) = last
                                && stamp <= t
                            {
                                // A frame already answered, sent again (the
                                // simulator re-sends when our answer was lost).
                                if stamp == t {
                                    repeat.add(part);
                                    if repeat.complete(need_reward).is_some() {
                                        repeat = Partial::default();
                                        self.summary.repeats += 1;
                                        self.publish_cmd(action)?;
                                    }
                                }
                                continue;
                            }
                            let p = pending.entry(stamp).or_default();
                            p.add(part);
                            if let Some((input, reward)) = p.complete(need_reward) {
                                // Older incomplete frames will never complete.
                                pending = pending.split_off(&(stamp + 1));
                                // Keeps the held readings current.
                                let _ = self.hold.fill(
                                    input.range.map(Some),
                                    input.colour.map(Some),
                                );
                                repeat = Partial::default();
                                if stopped_for.take().is_some() {
                                    info!("sensors back: resuming");
                                }
                                let action = self.tick(stamp, &input, reward)?;
                                last = Some((stamp, action));
                            } else if pending.len() > 16 {
                                let oldest = *pending.keys().next().expect("non-empty");
                                pending.remove(&oldest);
                            }
                        }
                    }
                }
                c = self.control.recv() => {
                    if !self.control(c)? {
                        return Ok(());
                    }
                }
                _ = async {
                    match deadline {
                        Some(d) => tokio::time::sleep_until(d.into()).await,
                        None => std::future::pending().await,
                    }
                } => {
                    let (&stamp, p) = pending
                        .iter_mut()
                        .min_by_key(|(_, p)| p.deadline(grace, timeout))
                        .expect("deadline implies a pending frame");
                    if !p.hold_tried {
                        // Lost messages: complete the frame from the last
                        // readings while they are recent enough.
                        p.hold_tried = true;
                        if let Some(reward) = p.reward_part(need_reward)
                            && let Filled::Held { input, held } = self.hold.fill(p.range, p.colour)
                        {
                            let names = ["ultrasonic/left", "ultrasonic/right", "colour/left", "colour/right"];
                            let which: Vec<&str> = (0..4).filter(|&k| held[k]).map(|k| names[k]).collect();
                            warn_throttled!(
                                self.throttle,
                                "held",
                                "lockstep: frame at t = {:.3} s still missing {} after {:.2} s: last readings held",
                                stamp as f64 * 1e-9,
                                which.join(", "),
                                grace.as_secs_f64()
                            );
                            self.summary.held += 1;
                            pending = pending.split_off(&(stamp + 1));
                            repeat = Partial::default();
                            if stopped_for.take().is_some() {
                                info!("sensors back: resuming");
                            }
                            let action = self.tick(stamp, &input, reward)?;
                            last = Some((stamp, action));
                        }
                        continue;
                    }
                    // A frame stayed incomplete: a sensor is silent. Stop the
                    // robot, learn nothing from it, and move on.
                    let missing = describe_missing(p, need_reward);
                    self.summary.paused += 1;
                    warn_throttled!(
                        self.throttle,
                        "silent",
                        "no complete frame for {:.2} s (missing: {missing}): robot stopped, learning paused",
                        timeout.as_secs_f64()
                    );
                    stopped_for = Some(stamp);
                    pending.remove(&stamp);
                    self.publish_cmd(Action::default())?;
                    last = Some((stamp, Action::default()));
                }
            }
        }
    }

    async fn run_realtime(&mut self) -> Result<(), BrainNodeError> {
        let period = Duration::from_secs_f64(self.params.control_period);
        let timeout = Duration::from_secs_f64(self.params.sensor_timeout);
        let mut ticker = tokio::time::interval(period);
        ticker.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        let mut range: [Option<(Instant, f32)>; 2] = [None; 2];
        let mut colour: [Option<(Instant, ColourSample)>; 2] = [None; 2];
        let mut reward_sum = 0.0f32;
        let mut reward_cause = Reward::NONE;
        let mut latest_stamp = 0u64;
        let mut paused = false;
        let started = Instant::now();
        loop {
            tokio::select! {
                _ = ticker.tick() => {
                    let now = Instant::now();
                    let fresh = |t: Option<Instant>| t.is_some_and(|t| now.duration_since(t) <= timeout);
                    let all_fresh = range.iter().all(|r| fresh(r.map(|x| x.0)))
                        && colour.iter().all(|c| fresh(c.map(|x| x.0)));
                    if all_fresh {
                        if paused {
                            info!("sensors back: resuming");
                            paused = false;
                        }
                        let input = SensorInput {
                            range: range.map(|r| r.expect("fresh").1),
                            colour: colour.map(|c| c.expect("fresh").1),
                        };
                        let r = (
                            std::mem::take(&mut reward_sum),
                            std::mem::replace(&mut reward_cause, Reward::NONE),
                        );
                        let stamp = if latest_stamp > 0 {
                            latest_stamp
                        } else {
                            now.duration_since(started).as_nanos() as u64
                        };
                        self.tick(stamp, &input, r)?;
                    } else {
                        // Stale data teaches nothing: drop the rewards too.
                        reward_sum = 0.0;
                        self.summary.paused += 1;
                        if !paused && now.duration_since(started) > timeout {
                            warn!(
                                "a sensor has been silent for over {:.2} s: robot stopped, learning paused",
                                timeout.as_secs_f64()
                            );
                        }
                        paused = true;
                        self.publish_cmd(Action::default())?;
                    }
                }
                m = next_in(&mut self.incoming, &mut self.rewards) => {
                    let Some(m) = m else { return Ok(()) };
                    match m {
                        In::Bad { topic, why } => {
                            self.summary.dropped += 1;
                            warn_throttled!(self.throttle, topic, "{topic}: dropped ({why})");
                        }
                        In::Phase(p) => self.phase_message(&p)?,
                        In::Part { stamp, part } => {
                            let now = Instant::now();
                            latest_stamp = latest_stamp.max(stamp);
                            match part {
                                Part::Range(s, r) => range[s] = Some((now, r)),
                                Part::Colour(s, c) => colour[s] = Some((now, c)),
                                // Bounded whatever the rate: dopamine is
                                // clamped, so summing beyond it adds nothing.
                                Part::Reward(r, c) => {
                                    reward_sum = (reward_sum + r).clamp(-1e3, 1e3);
                                    if c != Reward::NONE {
                                        reward_cause = c;
                                    }
                                }
                            }
                        }
                    }
                }
                c = self.control.recv() => {
                    if !self.control(c)? {
                        return Ok(());
                    }
                }
            }
        }
    }
}

fn describe_missing(p: &Partial, need_reward: bool) -> String {
    let mut m = Vec::new();
    for (s, side) in ["left", "right"].iter().enumerate() {
        if p.range[s].is_none() {
            m.push(format!("ultrasonic/{side}"));
        }
        if p.colour[s].is_none() {
            m.push(format!("colour/{side}"));
        }
    }
    if need_reward && p.reward.is_none() {
        m.push("reward".into());
    }
    m.join(", ")
}

/// The next message from the sensor or the reward queue (sensors first when
/// both are ready); `None` once both are closed.
async fn next_in(sensors: &mut mpsc::Receiver<In>, rewards: &mut mpsc::Receiver<In>) -> Option<In> {
    tokio::select! {
        biased;
        Some(m) = sensors.recv() => Some(m),
        Some(m) = rewards.recv() => Some(m),
        else => None,
    }
}

/// Reads `sub` in its own task; each message is checked by `check` into
/// what the loop takes, or into a `Bad` naming the topic.
fn spawn_reader_checked<T, F>(
    sub: ros2_client::Subscription<T>,
    topic: &'static str,
    tx: mpsc::Sender<In>,
    check: F,
) where
    T: serde::de::DeserializeOwned + Send + Sync + 'static,
    F: Fn(T) -> Result<In, String> + Send + 'static,
{
    spawn_reader(sub, tx, move |r| {
        match r.map_err(|e| format!("undecodable: {e}")).and_then(&check) {
            Ok(m) => m,
            Err(why) => In::Bad { topic, why },
        }
    });
}
