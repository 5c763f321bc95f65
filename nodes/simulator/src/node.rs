//! The simulator node: a [`Session`] behind ROS 2 topics.
//!
//! | topic (relative, remappable) | type | QoS | |
//! |---|---|---|---|
//! | `ultrasonic/left`, `ultrasonic/right` | `sensor_msgs/msg/Range` (Jazzy layout, or Humble's: `range_layout`) | `sensor_qos` (best effort) | published |
//! | `colour/left`, `colour/right` | `snn_nav_msgs/msg/ColourReading` | `sensor_qos` (best effort) | published |
//! | `odom` | `nav_msgs/msg/Odometry` (ground truth) | sensor data | published |
//! | `/clock` | `rosgraph_msgs/msg/Clock` | clock | published |
//! | `reward` | `snn_nav_msgs/msg/Reward` (from ground truth) | reliable | published |
//! | `episode` | `snn_nav_msgs/msg/EpisodeEvent` | events | published |
//! | `cmd_vel` | `geometry_msgs/msg/Twist` or `TwistStamped` | reliable | subscribed |
//! | `wheel_commands` | `std_msgs/msg/Float64MultiArray` `[left, right]` rad/s | reliable | subscribed |
//!
//! Every frame's messages carry the frame's simulated time as stamp.
//! Commands that are not finite, or per-wheel arrays not of length 2, are
//! refused with a rate-limited warning naming the topic, and the robot is
//! stopped; speeds beyond the robot's limits are clamped (with a warning).

use std::time::{Duration, Instant};

use ros2_client::{Context, NodeOptions};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::{Twist, TwistStamped};
use snn_nav_msgs::msg::{ColourReading, EpisodeEvent, Reward};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_msgs::sensor_msgs::{Range, RangeHumble};
use snn_nav_msgs::std_msgs::Float64MultiArray;
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::reader::Readers;
use snn_nav_ros::{Pub, PublishExt, RosNode, Tap, WarnThrottle, qos, warn_throttled};
use snn_nav_session::{Command, Event, Frame, ScenarioSource, Session, SessionError};
use snn_nav_wire::commands::{self, BadCommand};
use snn_nav_wire::{episode, odometry, reward, sensors};
use snn_nav_world::{LEFT, Outcome, RIGHT, ScenarioSet};
use tokio::sync::mpsc;
use tracing::{info, warn};

use snn_nav_config::{CmdVelType, RangeLayout, SimulatorParams, TimeMode};

/// Why the node stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum SimulatorError {
    /// Creating the node or one of its topics failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// The session refused its config or a scenario.
    #[error(transparent)]
    Session(#[from] SessionError),
    /// A scenario file could not be read.
    #[error("scenario file {path}: {message}")]
    ScenarioFile {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// Publishing failed.
    #[error(transparent)]
    Publish(#[from] snn_nav_ros::PublishError),
    /// The parameters to serve are not the node's (or not valid).
    #[error(transparent)]
    Params(#[from] snn_nav_config::ConfigError),
}

/// Requests from whoever runs the node in-process (the launcher, tests).
#[derive(Debug)]
pub enum Control {
    /// Start a new episode sequence now, labelled `phase` in episode events,
    /// optionally for a budget of simulated seconds.
    Begin {
        /// Where the scenarios come from.
        source: ScenarioSource,
        /// The label.
        phase: String,
        /// Simulated seconds after which the sequence ends (the episode in
        /// progress is truncated).
        budget_s: Option<f64>,
        /// Seconds an episode of this sequence lasts before it times out;
        /// `None`: the node's configured `world.episode.timeout`.
        timeout_s: Option<f64>,
    },
    /// New parameters, accepted by the parameter services: the dynamic
    /// one (`realtime_factor`) takes effect at once.
    Reconfigure(Box<SimulatorParams>),
    /// Stop the node's loop.
    Shutdown,
}

/// What the node is doing, as seen through its handle.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SimulatorStatus {
    /// The label of the current (or last) sequence.
    pub phase: String,
    /// Whether a sequence is running.
    pub active: bool,
    /// Sequences begun so far (the starting one included).
    pub sequences: u64,
    /// Episodes ended (outcome or truncation) in the current sequence.
    pub episodes_ended: u64,
    /// Simulated time (ns).
    pub time_ns: u64,
}

/// A handle to control a running node.
#[derive(Debug, Clone)]
pub struct SimulatorHandle {
    tx: mpsc::UnboundedSender<Control>,
    status: tokio::sync::watch::Receiver<SimulatorStatus>,
}

impl SimulatorHandle {
    /// Sends a request; false if the node has stopped.
    pub fn send(&self, c: Control) -> bool {
        self.tx.send(c).is_ok()
    }

    /// The node's status now.
    pub fn status(&self) -> SimulatorStatus {
        self.status.borrow().clone()
    }

    /// Waits until the node's status satisfies `f` (false if the node has
    /// stopped first).
    pub async fn wait_for(&mut self, f: impl Fn(&SimulatorStatus) -> bool) -> bool {
        self.status.wait_for(|s| f(s)).await.is_ok()
    }
}

/// What the node did, returned when it stops.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SimulatorSummary {
    /// Frames published (re-sends not counted).
    pub frames: u64,
    /// Commands received and applied.
    pub commands: u64,
    /// Commands refused as malformed.
    pub refused: u64,
    /// Lockstep frames re-sent after a timeout.
    pub resends: u64,
    /// Episodes ended (with an outcome).
    pub episodes: u64,
    /// Of those, reached the target.
    pub reached: u64,
    /// Of those, collided.
    pub collided: u64,
    /// Of those, timed out.
    pub timed_out: u64,
}

impl std::fmt::Display for SimulatorSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} episodes: {} reached, {} collided, {} timed out ({} frames, {} commands, {} refused)",
            self.episodes,
            self.reached,
            self.collided,
            self.timed_out,
            self.frames,
            self.commands,
            self.refused
        )
    }
}

enum Incoming {
    Command(Command),
    Bad {
        topic: &'static str,
        error: BadCommand,
    },
    ReadError {
        topic: &'static str,
        message: String,
    },
}

/// The ultrasonic publishers, in the `Range` layout chosen.
enum RangePubs {
    /// Jazzy's layout.
    Jazzy([Pub<Range>; 2]),
    /// Humble's layout (no `variance`).
    Humble([Pub<RangeHumble>; 2]),
}

impl RangePubs {
    fn send(&self, side: usize, m: Range) -> Result<(), snn_nav_ros::PublishError> {
        match self {
            Self::Jazzy(p) => p[side].send("ultrasonic", m),
            Self::Humble(p) => p[side].send("ultrasonic", RangeHumble::from(&m)),
        }
    }
}

struct Pubs {
    us: RangePubs,
    colour: [Pub<ColourReading>; 2],
    odom: Pub<Odometry>,
    clock: Pub<Clock>,
    reward: Pub<Reward>,
    episode: Pub<EpisodeEvent>,
}

/// The simulator node, ready to [`run`](SimulatorNode::run).
pub struct SimulatorNode {
    params: SimulatorParams,
    node: RosNode,
    pubs: Pubs,
    session: Session,
    phase: String,
    pending_started: Option<Event>,
    incoming: mpsc::Receiver<Incoming>,
    control: mpsc::UnboundedReceiver<Control>,
    throttle: WarnThrottle,
    summary: SimulatorSummary,
    active: bool,
    status: tokio::sync::watch::Sender<SimulatorStatus>,
    exit_when_done: bool,
    /// A sender of the control channel that does not keep it open, for
    /// the parameter server.
    control_tx: mpsc::WeakUnboundedSender<Control>,
}

fn read_scenarios(path: &str) -> Result<ScenarioSet, SimulatorError> {
    let text = std::fs::read_to_string(path).map_err(|e| SimulatorError::ScenarioFile {
        path: path.into(),
        message: e.to_string(),
    })?;
    ScenarioSet::from_json(&text).map_err(|e| SimulatorError::ScenarioFile {
        path: path.into(),
        message: e.to_string(),
    })
}

impl SimulatorNode {
    /// Creates the node `namespace`/`name` on `ctx`, its topics and its
    /// session. Must be called inside a tokio runtime (it spawns the
    /// subscription readers).
    pub fn new(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: SimulatorParams,
    ) -> Result<(Self, SimulatorHandle), SimulatorError> {
        Self::new_tapped(ctx, namespace, name, remaps, params, None)
    }

    /// [`Self::new`], its publishers copying what they publish to `tap`
    /// (a recording in the same process).
    pub fn new_tapped(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: SimulatorParams,
        tap: Option<Tap>,
    ) -> Result<(Self, SimulatorHandle), SimulatorError> {
        let mut node = RosNode::new(ctx, namespace, name, remaps, NodeOptions::new())?;
        node.set_tap(tap);
        let sensor = snn_nav_wire::inputs::sensor_qos(&params.sensor_qos);
        let us = match params.range_layout {
            RangeLayout::Jazzy => RangePubs::Jazzy([
                node.publisher("ultrasonic/left", Range::type_name(), sensor.clone())?,
                node.publisher("ultrasonic/right", Range::type_name(), sensor.clone())?,
            ]),
            RangeLayout::Humble => RangePubs::Humble([
                node.publisher("ultrasonic/left", RangeHumble::type_name(), sensor.clone())?,
                node.publisher("ultrasonic/right", RangeHumble::type_name(), sensor.clone())?,
            ]),
        };
        let pubs = Pubs {
            us,
            colour: [
                node.publisher("colour/left", ColourReading::type_name(), sensor.clone())?,
                node.publisher("colour/right", ColourReading::type_name(), sensor.clone())?,
            ],
            odom: node.publisher("odom", Odometry::type_name(), sensor)?,
            clock: node.publisher("/clock", Clock::type_name(), qos::clock())?,
            reward: node.publisher("reward", Reward::type_name(), qos::reliable())?,
            episode: node.publisher("episode", EpisodeEvent::type_name(), qos::events())?,
        };

        let (tx, incoming) = mpsc::channel(1024);
        let mut readers = Readers::new();
        match params.cmd_vel_type {
            CmdVelType::Twist => {
                let sub =
                    node.subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())?;
                readers.add(sub, tx.clone(), |r| {
                    decode_command("cmd_vel", r, |t: Twist| commands::twist_command(&t))
                });
            }
            CmdVelType::TwistStamped => {
                let sub = node.subscription::<TwistStamped>(
                    "cmd_vel",
                    TwistStamped::type_name(),
                    qos::reliable(),
                )?;
                readers.add(sub, tx.clone(), |r| {
                    decode_command("cmd_vel", r, |t: TwistStamped| {
                        commands::twist_command(&t.twist)
                    })
                });
            }
        }
        let sub = node.subscription::<Float64MultiArray>(
            "wheel_commands",
            Float64MultiArray::type_name(),
            qos::reliable(),
        )?;
        readers.add(sub, tx, |r| {
            decode_command("wheel_commands", r, |a: Float64MultiArray| {
                commands::wheels_command(&a)
            })
        });
        readers.spawn();

        let ep = &params.episodes;
        let source = if ep.scenario_file.is_empty() {
            ScenarioSource::Generated {
                seed: ep.seed,
                episodes: (ep.count > 0).then_some(ep.count),
            }
        } else {
            let mut set = read_scenarios(&ep.scenario_file)?;
            if ep.count > 0 {
                set.scenarios.truncate(ep.count as usize);
            }
            ScenarioSource::Replay(set)
        };
        let (session, started) = Session::new(
            params.world.clone(),
            params.reward.clone(),
            &params.session(),
            source,
        )?;
        let (ctl_tx, control) = mpsc::unbounded_channel();
        let active = params.episodes.autostart;
        let (status, status_rx) = tokio::sync::watch::channel(SimulatorStatus {
            phase: params.episodes.phase.clone(),
            active,
            sequences: u64::from(active),
            episodes_ended: 0,
            time_ns: 0,
        });
        Ok((
            Self {
                phase: params.episodes.phase.clone(),
                params,
                node,
                pubs,
                session,
                pending_started: Some(started),
                incoming,
                control,
                throttle: WarnThrottle::new(Duration::from_secs(1)),
                summary: SimulatorSummary::default(),
                active,
                status,
                exit_when_done: false,
                control_tx: ctl_tx.downgrade(),
            },
            SimulatorHandle {
                tx: ctl_tx,
                status: status_rx,
            },
        ))
    }

    /// The node's fully resolved name of a topic (for tests and logs).
    pub fn resolve(&self, topic: &str) -> String {
        self.node.resolve(topic).unwrap_or_else(|e| e.to_string())
    }

    /// Runs until [`Control::Shutdown`] (or the handle is dropped).
    pub async fn run(mut self) -> Result<SimulatorSummary, SimulatorError> {
        info!(
            node = %snn_nav_ros::names::fully_qualified(self.node.namespace(), self.node.name()),
            mode = ?self.params.time_mode,
            "simulator running"
        );
        match self.params.time_mode {
            TimeMode::Lockstep => self.run_lockstep().await?,
            TimeMode::Realtime => self.run_realtime().await?,
        }
        Ok(self.summary)
    }

    /// Handles a control request; returns false on shutdown.
    fn control(&mut self, c: Option<Control>) -> Result<bool, SimulatorError> {
        match c {
            Some(Control::Begin {
                source,
                phase,
                budget_s,
                timeout_s,
            }) => {
                let timeout = timeout_s.unwrap_or(self.params.world.episode.timeout);
                self.session.set_episode_timeout(timeout)?;
                let started = self.session.begin_with_budget(source, budget_s)?;
                self.phase = phase.clone();
                self.active = true;
                self.pending_started = Some(started);
                self.status.send_modify(|s| {
                    s.phase = phase;
                    s.active = true;
                    s.sequences += 1;
                    s.episodes_ended = 0;
                });
                Ok(true)
            }
            Some(Control::Reconfigure(p)) => {
                // Only realtime_factor is dynamic; the loop re-reads it.
                self.params.realtime_factor = p.realtime_factor;
                info!(realtime_factor = p.realtime_factor, "parameters applied");
                Ok(true)
            }
            Some(Control::Shutdown) | None => Ok(false),
        }
    }

    /// Serves the ROS 2 parameter services (see [`snn_nav_ros::params`])
    /// over `tree`, the merged parameters the node was loaded from; an
    /// accepted `realtime_factor` paces the realtime loop from then on.
    pub fn serve_parameters(
        mut self,
        tree: snn_nav_config::Params,
    ) -> Result<Self, SimulatorError> {
        let live = snn_nav_config::LiveParams::<SimulatorParams>::new(tree)?;
        let tx = self.control_tx.clone();
        snn_nav_ros::params::serve(&mut self.node, live, move |p: &SimulatorParams| {
            if let Some(tx) = tx.upgrade() {
                let _ = tx.send(Control::Reconfigure(Box::new(p.clone())));
            }
        })?;
        Ok(self)
    }

    /// Stops when the episode sequence is over (`episodes.count` reached)
    /// instead of waiting for the next `Begin`: a node run by hand ends
    /// there; one run by the launcher waits for its next phase.
    pub fn exit_when_done(mut self, yes: bool) -> Self {
        self.exit_when_done = yes;
        self
    }

    fn set_idle(&mut self) {
        self.active = false;
        let t = self.session.time_ns();
        self.status.send_modify(|s| {
            s.active = false;
            s.time_ns = t;
        });
    }

    /// Publishes the current frame (and a pending `Started` event first).
    fn publish_current(&mut self) -> Result<Option<Frame>, SimulatorError> {
        let Some(frame) = self.session.frame() else {
            return Ok(None);
        };
        if let Some(started) = self.pending_started.take() {
            self.publish_event(&started, frame.time_ns)?;
        }
        self.publish_frame(&frame)?;
        self.summary.frames += 1;
        Ok(Some(frame))
    }

    fn publish_frame(&self, f: &Frame) -> Result<(), SimulatorError> {
        let p = &self.params;
        let w = &p.world;
        let ns = f.time_ns;
        if p.publish_clock {
            self.pubs.clock.send("/clock", odometry::clock(ns))?;
        }
        self.pubs
            .odom
            .send("odom", odometry::odometry(f, &p.frames))?;
        self.pubs.reward.send(
            "reward",
            reward::reward_message(ns, &p.frames.base, &f.reward),
        )?;
        if !sensors_due(ns, p.control_period, p.sensor_period) {
            return Ok(());
        }
        let us_frames = [&p.frames.ultrasonic_left, &p.frames.ultrasonic_right];
        let colour_frames = [&p.frames.colour_left, &p.frames.colour_right];
        for side in [LEFT, RIGHT] {
            // A lost message (fault injection) is simply not published.
            if !f.lost[side] {
                self.pubs.us.send(
                    side,
                    sensors::range_message(
                        ns,
                        us_frames[side],
                        &f.readings.ultrasonic[side],
                        w.ultrasonic.noise_std,
                    ),
                )?;
            }
            if !f.lost[2 + side] {
                self.pubs.colour[side].send(
                    "colour",
                    sensors::colour_message(
                        ns,
                        colour_frames[side],
                        &f.readings.colour[side],
                        w.colour.field_of_view,
                        w.colour.max_range,
                    ),
                )?;
            }
        }
        Ok(())
    }

    fn publish_event(&mut self, e: &Event, ns: u64) -> Result<(), SimulatorError> {
        if matches!(e, Event::Ended { .. } | Event::Truncated { .. }) {
            self.status.send_modify(|s| {
                s.episodes_ended += 1;
                s.time_ns = ns;
            });
        }
        if let Event::Ended {
            episode,
            outcome,
            stats,
            ..
        } = e
        {
            self.summary.episodes += 1;
            match outcome {
                Outcome::Reached => self.summary.reached += 1,
                Outcome::Collided => self.summary.collided += 1,
                Outcome::TimedOut => self.summary.timed_out += 1,
            }
            info!(
                phase = %self.phase,
                episode,
                %outcome,
                duration_s = stats.elapsed,
                "episode ended"
            );
        }
        if let Some(m) = episode::episode_event(e, ns, &self.phase, &self.params.frames.odom) {
            self.pubs.episode.send("episode", m)?;
        }
        Ok(())
    }

    fn apply(&mut self, cmd: Command) -> Result<(), SimulatorError> {
        let frame_ns = self.session.time_ns();
        let report = self.session.apply(cmd)?;
        if report.clamped {
            warn_throttled!(
                self.throttle,
                "clamped",
                "command beyond the robot's limits: clamped"
            );
        }
        if let Some(e) = &report.refused {
            warn_throttled!(
                self.throttle,
                "refused",
                "command refused, robot stopped: {e}"
            );
        }
        for e in &report.events {
            match e {
                Event::Started { .. } => self.pending_started = Some(e.clone()),
                _ => self.publish_event(e, frame_ns)?,
            }
        }
        Ok(())
    }

    /// Turns an incoming message into a command to apply, logging bad ones.
    fn accept(&mut self, m: Incoming) -> Option<Command> {
        match m {
            Incoming::Command(c) => {
                self.summary.commands += 1;
                Some(c)
            }
            Incoming::Bad { topic, error } => {
                self.summary.refused += 1;
                warn_throttled!(
                    self.throttle,
                    topic,
                    "{topic}: refused ({error}); robot stopped"
                );
                Some(Command::Stop)
            }
            Incoming::ReadError { topic, message } => {
                warn_throttled!(
                    self.throttle,
                    topic,
                    "{topic}: undecodable message dropped: {message}"
                );
                None
            }
        }
    }

    async fn run_lockstep(&mut self) -> Result<(), SimulatorError> {
        let resend = Duration::from_secs_f64(self.params.lockstep_resend);
        loop {
            if !self.active {
                let c = self.control.recv().await;
                if !self.control(c)? {
                    return Ok(());
                }
                continue;
            }
            // Answers to earlier frames must not count for this one.
            while self.incoming.try_recv().is_ok() {}
            let Some(frame) = self.publish_current()? else {
                self.set_idle();
                if self.exit_when_done {
                    return Ok(());
                }
                continue;
            };
            let mut waited = Instant::now();
            let cmd = loop {
                tokio::select! {
                    m = self.incoming.recv() => {
                        let Some(m) = m else { return Ok(()) };
                        if let Some(c) = self.accept(m) {
                            break Some(c);
                        }
                    }
                    c = self.control.recv() => {
                        // New parameters change nothing of the frame
                        // waiting for its command: keep waiting.
                        let reconfigure = matches!(c, Some(Control::Reconfigure(_)));
                        if !self.control(c)? {
                            return Ok(());
                        }
                        if !reconfigure {
                            break None;
                        }
                    }
                    _ = tokio::time::sleep_until((waited + resend).into()) => {
                        self.summary.resends += 1;
                        warn_throttled!(
                            self.throttle,
                            "lockstep",
                            "lockstep: no command for the frame at t = {:.3} s within {:.2} s; re-sending it",
                            frame.time_ns as f64 * 1e-9,
                            resend.as_secs_f64()
                        );
                        self.publish_frame(&frame)?;
                        waited = Instant::now();
                    }
                }
            };
            if let Some(cmd) = cmd {
                self.apply(cmd)?;
            }
        }
    }

    async fn run_realtime(&mut self) -> Result<(), SimulatorError> {
        let pace = |p: &SimulatorParams| {
            let period = Duration::from_secs_f64(p.control_period / p.realtime_factor);
            let mut ticker = tokio::time::interval(period);
            ticker.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
            let watchdog = Duration::from_secs_f64(p.watchdog_timeout / p.realtime_factor);
            (ticker, watchdog)
        };
        let mut factor = self.params.realtime_factor;
        let (mut ticker, mut watchdog) = pace(&self.params);
        let mut latest = Command::Stop;
        let mut last_cmd: Option<Instant> = None;
        let mut stopped_by_watchdog = true;
        if self.active {
            self.publish_current()?;
        }
        loop {
            tokio::select! {
                _ = ticker.tick(), if self.active => {
                    let fresh = last_cmd.is_some_and(|t| t.elapsed() <= watchdog);
                    let cmd = if fresh {
                        stopped_by_watchdog = false;
                        latest
                    } else {
                        if !stopped_by_watchdog && last_cmd.is_some() {
                            warn!(
                                "watchdog: no command for {:.2} s; robot stopped",
                                self.params.watchdog_timeout
                            );
                        }
                        stopped_by_watchdog = true;
                        Command::Stop
                    };
                    self.apply(cmd)?;
                    if self.publish_current()?.is_none() {
                        self.set_idle();
                        if self.exit_when_done {
                            return Ok(());
                        }
                    }
                }
                m = self.incoming.recv() => {
                    let Some(m) = m else { return Ok(()) };
                    if let Some(c) = self.accept(m) {
                        latest = c;
                        last_cmd = Some(Instant::now());
                    }
                }
                c = self.control.recv() => {
                    let reconfigure = matches!(c, Some(Control::Reconfigure(_)));
                    if !self.control(c)? {
                        return Ok(());
                    }
                    if self.params.realtime_factor != factor {
                        factor = self.params.realtime_factor;
                        (ticker, watchdog) = pace(&self.params);
                    }
                    if self.active && !reconfigure {
                        self.publish_current()?;
                    }
                }
            }
        }
    }
}

/// A received command message, decoded and checked.
fn decode_command<T>(
    topic: &'static str,
    r: Result<T, String>,
    decode: impl Fn(T) -> Result<Command, BadCommand>,
) -> Incoming {
    match r {
        Ok(m) => match decode(m) {
            Ok(c) => Incoming::Command(c),
            Err(error) => Incoming::Bad { topic, error },
        },
        Err(message) => Incoming::ReadError { topic, message },
    }
}

/// Whether the frame at `ns` publishes the sensors: every frame when
/// `sensor_period` is 0, else the first frame at or after each multiple of
/// it (a multiple in the control period ending at `ns`).
fn sensors_due(ns: u64, control_period: f64, sensor_period: f64) -> bool {
    if sensor_period <= 0.0 {
        return true;
    }
    let sp = ((sensor_period * 1e9).round() as u64).max(1);
    let cp = (control_period * 1e9).round() as u64;
    ns / sp > ns.saturating_sub(cp) / sp || ns == 0
}

#[cfg(test)]
mod sensor_period_tests {
    use super::sensors_due;

    #[test]
    fn sensors_go_out_once_per_sensor_period() {
        let frames = |sp: f64| {
            (0..1000u64)
                .filter(|k| sensors_due(k * 10_000_000, 0.01, sp))
                .count()
        };
        assert_eq!(frames(0.0), 1000);
        assert_eq!(frames(0.01), 1000);
        assert_eq!(frames(0.05), 200);
        assert_eq!(frames(0.1), 100);
        // 30 Hz: a multiple of 1/30 s falls in 300 of the 1000 periods.
        assert_eq!(frames(1.0 / 30.0), 300);
    }
}
