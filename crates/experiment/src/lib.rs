//! The paper's experiment protocol, in-process (no DDS): a training phase
//! and a testing phase over a [`Session`], with any [`Controller`] (the
//! spiking brain, or a baseline), recording what the results table and the
//! figures need.
//!
//! The simulator node runs the same [`Session`] and the brain node the same
//! [`Brain`], and both paths convert readings and commands through the same
//! precision (f32 sensors, f64 twists), so the same seeds give the same
//! outcomes in-process and over DDS in lockstep (a test proves it).
//!
//! Protocol (paper 3.2-3.3): every episode draws a random start, target and
//! obstacles; it ends on reaching, collision or timeout. Training runs for
//! a budget of simulated seconds (the paper: 1000 s), cutting the episode
//! in progress when it runs out; testing runs a fixed number of episodes
//! (the paper: 100) on scenarios never seen in training (another seed),
//! with the controller frozen.

pub mod baselines;
pub mod checkpoint;
pub mod qlearning;
pub mod stats;

use serde::{Deserialize, Serialize};
use snn_nav_brain::{
    Action, Brain, BrainConfig, BrainError, ColourSample, Filled, Phase, SensorHold, SensorInput,
};
use snn_nav_reward::{Cause, RewardConfig, SensorJudge, SensorRewardConfig, SensorView};
use snn_nav_session::{
    Command, Event, Frame, ScenarioSource, Session, SessionConfig, SessionError,
};
use snn_nav_world::{Outcome, WorldConfig};

pub use snn_nav_brain::record::{
    Block, RasterRecord, Recorder, Records, WeightChange, WeightMatrix,
};

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The session refused its config or a scenario.
    #[error(transparent)]
    Session(#[from] SessionError),
    /// The brain refused its config or an input.
    #[error(transparent)]
    Brain(#[from] BrainError),
    /// A controller failed.
    #[error("{controller}: {message}")]
    Controller {
        /// Its name.
        controller: String,
        /// What went wrong.
        message: String,
    },
    /// A training checkpoint is malformed, or belongs to another run.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// A training checkpoint's header is not valid JSON.
    #[error("checkpoint: header")]
    CheckpointHeader(#[source] serde_json::Error),
    /// A training checkpoint could not be written.
    #[error("checkpoint: could not be written")]
    CheckpointWrite(#[source] snn_nav_persist::PersistError),
    /// The run was asked to stop and has written a checkpoint to resume
    /// from ([`checkpoint::Checkpoints::stop`]).
    #[error("stopped at training episode {episode}, after writing a checkpoint to resume from")]
    Stopped {
        /// The training episode the checkpoint resumes at.
        episode: u32,
    },
    /// The protocol is invalid.
    #[error("protocol.{field}: {message}")]
    Protocol {
        /// The field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

/// The training phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainProtocol {
    /// Simulated seconds of training (the paper: 1000).
    pub sim_seconds: f64,
    /// Seed of the training scenarios.
    pub scenario_seed: u64,
    /// Where the training reward comes from.
    #[serde(default)]
    pub teacher: Teacher,
}

/// Where the training reward comes from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Teacher {
    /// The simulator's ground truth (the paper's rule on true distances).
    #[default]
    GroundTruth,
    /// The reward node's rule on the robot's own sensor readings, as on a
    /// real robot ([`Setup::sensor_rule`]).
    Sensors,
}

/// The testing phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestProtocol {
    /// Episodes (the paper: 100).
    pub episodes: u32,
    /// Seed of the testing scenarios (unlike training's, so they are never
    /// seen in training).
    pub scenario_seed: u64,
    /// Seconds a testing episode lasts before it ends as timed out; 0: the
    /// world's `episode.timeout`, as in training. The paper's episodes end
    /// only by reaching or colliding; a long timeout (300 s) comes close to
    /// that while still ending an episode whose robot is trapped.
    pub timeout: f64,
}

impl TestProtocol {
    /// The testing episode length (s) in a world whose own timeout is
    /// `world_timeout`.
    pub fn timeout_in(&self, world_timeout: f64) -> f64 {
        if self.timeout > 0.0 {
            self.timeout
        } else {
            world_timeout
        }
    }
}

/// What is recorded for figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordProtocol {
    /// A pose every this many control periods (0: no trajectories).
    pub trajectory_every: u32,
    /// Group mean weights every this many simulated seconds.
    pub weights_every: f64,
    /// Spike raster for this many simulated seconds at the start of each
    /// phase (0: none).
    pub raster_seconds: f64,
}

/// The whole protocol (`config/experiment.yaml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Protocol {
    /// Training.
    pub train: TrainProtocol,
    /// Testing.
    pub test: TestProtocol,
    /// Recording.
    pub record: RecordProtocol,
}

impl Protocol {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), ExperimentError> {
        let bad = |field, message: String| ExperimentError::Protocol { field, message };
        // `note` says what 0 means, where it means something.
        let non_negative = |field, v: f64, note: &str| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(bad(
                    field,
                    format!("must be finite and >= 0{note}, got {v}"),
                ))
            }
        };
        non_negative("train.sim_seconds", self.train.sim_seconds, "")?;
        non_negative(
            "test.timeout",
            self.test.timeout,
            " (0: the world's episode.timeout)",
        )?;
        if self.train.scenario_seed == self.test.scenario_seed {
            return Err(bad(
                "test.scenario_seed",
                "must differ from train.scenario_seed: testing is on unseen scenarios".into(),
            ));
        }
        if !(self.record.weights_every.is_finite() && self.record.weights_every > 0.0) {
            return Err(bad(
                "record.weights_every",
                format!("must be finite and > 0, got {}", self.record.weights_every),
            ));
        }
        non_negative("record.raster_seconds", self.record.raster_seconds, "")
    }
}

/// Anything that drives the robot from its sensors: the spiking brain or a
/// baseline.
pub trait Controller {
    /// A short name for tables.
    fn name(&self) -> String;
    /// Switches between training (learning) and testing (frozen).
    fn set_phase(&mut self, phase: Phase) -> Result<(), ExperimentError>;
    /// One control period: the readings and the reward judged for the
    /// period that just ended (`target_reached` when that reward is for
    /// reaching the target), to a command.
    fn act(
        &mut self,
        input: &SensorInput,
        reward: f32,
        target_reached: bool,
    ) -> Result<Action, ExperimentError>;
    /// Group mean weights `(pre, post, mean)`, for controllers that have
    /// them.
    fn group_weights(&mut self) -> Option<GroupMeans> {
        None
    }
    /// What the controller recorded for figures (rasters, the first-reward
    /// weight change), taken once.
    fn take_records(&mut self) -> Option<Records> {
        None
    }
    /// Periods a lost sensor message is replaced by the last reading of its
    /// channel (the controller's `encoding.hold_periods`).
    fn hold_periods(&self) -> u32;
    /// The whole state as bytes, for a training checkpoint
    /// ([`checkpoint`]); [`Controller::load_state`] goes on from them
    /// exactly. `None` when it cannot be saved now (the checkpoint then
    /// waits for the next episode start) or at all (the default).
    fn save_state(&self) -> Option<Vec<u8>> {
        None
    }
    /// Goes on from [`Controller::save_state`]'s bytes.
    fn load_state(&mut self, _bytes: &[u8]) -> Result<(), ExperimentError> {
        Err(ExperimentError::Controller {
            controller: self.name(),
            message: "this controller cannot be resumed from a checkpoint".into(),
        })
    }
}

/// The spiking brain as a [`Controller`].
pub struct BrainController {
    brain: Brain,
    name: String,
    recorder: Recorder,
    /// The group means sampled in the current testing phase: its weights
    /// are frozen (bit-identical throughout), so one sample serves them all.
    frozen_means: Option<GroupMeans>,
}

impl BrainController {
    /// A fresh brain from `cfg` and `seed`, recording rasters of
    /// `raster_seconds` at each phase start.
    pub fn new(cfg: BrainConfig, seed: u64, raster_seconds: f64) -> Result<Self, ExperimentError> {
        Ok(Self::from_brain(
            Brain::new(cfg, seed)?,
            "snn",
            raster_seconds,
        ))
    }

    /// Wraps an existing brain under `name`.
    pub fn from_brain(brain: Brain, name: &str, raster_seconds: f64) -> Self {
        let period = f64::from(brain.config().encoding.period_ms) * 1e-3;
        Self {
            brain,
            name: name.into(),
            recorder: Recorder::new(raster_seconds, period),
            frozen_means: None,
        }
    }

    fn time_s(&self) -> f64 {
        self.brain.network().time_ms() as f64 * 1e-3
    }

    /// The brain.
    pub fn brain(&self) -> &Brain {
        &self.brain
    }

    /// The brain, mutably (forgets the testing phase's cached group
    /// means: the caller may change anything).
    pub fn brain_mut(&mut self) -> &mut Brain {
        self.frozen_means = None;
        &mut self.brain
    }
}

impl Controller for BrainController {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn set_phase(&mut self, phase: Phase) -> Result<(), ExperimentError> {
        self.brain.set_phase(phase)?;
        self.frozen_means = None;
        let t = self.time_s();
        self.recorder.phase_started(&mut self.brain, t);
        Ok(())
    }

    fn act(
        &mut self,
        input: &SensorInput,
        reward: f32,
        target_reached: bool,
    ) -> Result<Action, ExperimentError> {
        let t = self.time_s();
        self.recorder.before_tick(&self.brain, target_reached, t);
        let a = self.brain.tick(input, reward)?;
        self.recorder.after_tick(&mut self.brain);
        Ok(a)
    }

    fn group_weights(&mut self) -> Option<GroupMeans> {
        if self.brain.phase() != Phase::Test {
            return Some(self.brain.group_weights());
        }
        Some(
            self.frozen_means
                .get_or_insert_with(|| self.brain.group_weights())
                .clone(),
        )
    }

    fn take_records(&mut self) -> Option<Records> {
        Some(self.recorder.take(&mut self.brain))
    }

    fn hold_periods(&self) -> u32 {
        self.brain.config().encoding.hold_periods
    }

    /// A sealed envelope of kind [`BRAIN_CONTROLLER_KIND`] around: the
    /// recorder's state as JSON, preceded by its length (u64 LE), then
    /// [`Brain::encode`]'s bytes. `None` while a raster window is open.
    fn save_state(&self) -> Option<Vec<u8>> {
        let rec = serde_json::to_vec(&self.recorder.save()?).expect("recorder state serialises");
        let mut payload = (rec.len() as u64).to_le_bytes().to_vec();
        payload.extend_from_slice(&rec);
        payload.extend_from_slice(&self.brain.encode());
        Some(snn_nav_persist::seal(BRAIN_CONTROLLER_KIND, 1, &payload))
    }

    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ExperimentError> {
        let bad = |m: String| ExperimentError::Controller {
            controller: self.name.clone(),
            message: m,
        };
        let payload = snn_nav_persist::open(bytes, BRAIN_CONTROLLER_KIND, 1)
            .map_err(|e| bad(e.to_string()))?;
        let (len, rest) = payload
            .split_at_checked(8)
            .ok_or_else(|| bad("state truncated".into()))?;
        let len = u64::from_le_bytes(len.try_into().expect("8 bytes"));
        let (rec, brain) = usize::try_from(len)
            .ok()
            .and_then(|n| rest.split_at_checked(n))
            .ok_or_else(|| bad(format!("recorder state of {len} bytes truncated")))?;
        let rec: snn_nav_brain::record::RecorderState =
            serde_json::from_slice(rec).map_err(|e| bad(format!("recorder state: {e}")))?;
        self.brain = Brain::decode(self.brain.config().clone(), brain)?;
        self.frozen_means = None;
        self.recorder = Recorder::restore(rec);
        Ok(())
    }
}

/// Envelope kind of a [`BrainController`]'s saved state (version 1).
pub const BRAIN_CONTROLLER_KIND: &str = "snn-nav brain controller";

/// A frame's readings as the brain receives them: the same f32 values the
/// ROS messages carry.
pub fn frame_input(f: &Frame) -> SensorInput {
    let r = &f.readings;
    SensorInput {
        range: r.ultrasonic.map(|u| u.range),
        colour: r.colour.map(|c| ColourSample {
            r: c.colour.r,
            g: c.colour.g,
            b: c.colour.b,
            a: c.colour.a,
            intensity: c.intensity,
        }),
    }
}

/// A frame's readings as they reach the brain when some messages are
/// lost (fault injection): through the brain's [`SensorHold`].
pub fn received(hold: &mut SensorHold, f: &Frame) -> Filled {
    let input = frame_input(f);
    let got = |k: usize| !f.lost[k];
    hold.fill(
        [0, 1].map(|s| got(s).then_some(input.range[s])),
        [0, 1].map(|s| got(2 + s).then_some(input.colour[s])),
    )
}

/// The reward as the brain receives it (`snn_nav_msgs/Reward.reward` is a
/// float32).
pub fn frame_reward(f: &Frame) -> f32 {
    f.reward.value as f32
}

/// An action as the simulator receives it (`geometry_msgs/Twist`, f64).
pub fn action_command(a: Action) -> Command {
    Command::Twist {
        linear: a.linear,
        angular: a.angular,
    }
}

/// One episode's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// Index within its phase.
    pub episode: u32,
    /// The scenario's seed (scenarios are regenerated from it for figures).
    pub scenario_seed: Option<u64>,
    /// How it ended; `None` when cut by the time budget.
    pub outcome: Option<Outcome>,
    /// Episode time (s).
    pub duration: f64,
    /// Distance travelled (m).
    pub path_length: f64,
    /// Start to target (m).
    pub straight_line_distance: f64,
    /// Poses `[x, y, theta]` every `record.trajectory_every` periods.
    pub trajectory: Vec<[f32; 3]>,
}

/// Rates and means over a phase's completed episodes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Rates {
    /// Completed episodes (truncated ones excluded).
    pub episodes: u32,
    /// Fraction that reached the target.
    pub reached: f64,
    /// Fraction that collided.
    pub collided: f64,
    /// Fraction that timed out.
    pub timed_out: f64,
    /// Mean time to target over reached episodes (s; NaN if none).
    pub mean_time_to_target: f64,
    /// Mean path length over straight-line distance, reached episodes (NaN
    /// if none).
    pub path_ratio: f64,
}

impl Rates {
    /// The rates of `episodes`.
    pub fn of(episodes: &[EpisodeRecord]) -> Self {
        let done: Vec<&EpisodeRecord> = episodes.iter().filter(|e| e.outcome.is_some()).collect();
        let n = done.len() as f64;
        let count = |o: Outcome| done.iter().filter(|e| e.outcome == Some(o)).count() as f64;
        let reached: Vec<&&EpisodeRecord> = done
            .iter()
            .filter(|e| e.outcome == Some(Outcome::Reached))
            .collect();
        let mean = |f: &dyn Fn(&EpisodeRecord) -> f64| {
            if reached.is_empty() {
                f64::NAN
            } else {
                reached.iter().map(|e| f(e)).sum::<f64>() / reached.len() as f64
            }
        };
        let frac = |x: f64| if n > 0.0 { x / n } else { f64::NAN };
        Self {
            episodes: done.len() as u32,
            reached: frac(count(Outcome::Reached)),
            collided: frac(count(Outcome::Collided)),
            timed_out: frac(count(Outcome::TimedOut)),
            mean_time_to_target: mean(&|e| e.duration),
            path_ratio: mean(&|e| e.path_length / e.straight_line_distance),
        }
    }
}

/// Mean weight per connection group: `(pre, post, mean)`.
pub type GroupMeans = Vec<(String, String, f64)>;

/// Group mean weights at one time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeightSample {
    /// Simulated time since the phase began (s).
    pub t: f64,
    /// `(pre, post, mean)` per connection group.
    pub groups: GroupMeans,
}

/// One phase's results.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PhaseResult {
    /// Episodes in order (the last one may be truncated).
    pub episodes: Vec<EpisodeRecord>,
    /// Simulated seconds the phase ran.
    pub sim_seconds: f64,
    /// Group mean weights over time (controllers that have them).
    pub weights: Vec<WeightSample>,
    /// Spikes over the first `record.raster_seconds` (controllers with
    /// neurons).
    pub raster: Option<RasterRecord>,
    /// Weight change at the first target reward (training only).
    pub first_reward: Option<WeightChange>,
    /// Periods with a lost sensor message completed from held readings
    /// ([`SensorHold`]).
    #[serde(default)]
    pub held_periods: u64,
    /// Periods with no usable readings (held ones too old): the robot was
    /// stopped and the controller not run, as the brain node does.
    #[serde(default)]
    pub stopped_periods: u64,
}

impl PhaseResult {
    /// Rates over the completed episodes.
    pub fn rates(&self) -> Rates {
        Rates::of(&self.episodes)
    }
}

/// Runs one phase: a new episode sequence from `source` (with an optional
/// budget of simulated seconds), the controller in `phase`, until the
/// sequence finishes.
pub fn run_phase(
    session: &mut Session,
    controller: &mut dyn Controller,
    phase: Phase,
    source: ScenarioSource,
    budget_s: Option<f64>,
    record: &RecordProtocol,
) -> Result<PhaseResult, ExperimentError> {
    controller.set_phase(phase)?;
    let started = session.begin_with_budget(source, budget_s)?;
    let progress =
        checkpoint::PhaseProgress::start(session.time_ns(), &started, controller.hold_periods());
    continue_phase(session, controller, phase, progress, record, None, None)
}

/// Called at every episode start of a phase (after its `Started` event,
/// before its first frame) with the session, the controller and where the
/// phase stands: the training checkpoints' hook.
pub type EpisodeHook<'a> = dyn FnMut(&Session, &mut dyn Controller, checkpoint::ProgressRef<'_>) -> Result<(), ExperimentError>
    + 'a;

/// [`run_phase`] from `progress` (a phase just begun, or one resumed at an
/// episode start), calling `hook` at each later episode start. With a
/// `judge`, the controller is rewarded by it from the readings (the reward
/// node's view) instead of by the session's ground truth; it starts afresh
/// at every episode start, since the robot's jump to its new start is not
/// the robot's doing.
pub fn continue_phase(
    session: &mut Session,
    controller: &mut dyn Controller,
    phase: Phase,
    progress: checkpoint::PhaseProgress,
    record: &RecordProtocol,
    mut hook: Option<&mut EpisodeHook<'_>>,
    mut judge: Option<SensorJudge>,
) -> Result<PhaseResult, ExperimentError> {
    let checkpoint::PhaseProgress {
        t0_ns: t0,
        mut result,
        mut current,
        mut periods,
        next_weights_ns: mut next_weights,
        hold,
    } = progress;
    let mut hold = SensorHold::from_state(&hold);
    let weights_every_ns = (record.weights_every * 1e9).round() as u64;
    while let Some(frame) = session.frame() {
        if frame.time_ns >= next_weights {
            if let Some(groups) = controller.group_weights() {
                result.weights.push(WeightSample {
                    t: (frame.time_ns - t0) as f64 * 1e-9,
                    groups,
                });
            }
            next_weights += weights_every_ns;
        }
        if record.trajectory_every > 0
            && periods.is_multiple_of(u64::from(record.trajectory_every))
            && let Some(rec) = current.as_mut()
        {
            rec.trajectory.push([
                frame.pose.x as f32,
                frame.pose.y as f32,
                frame.pose.theta as f32,
            ]);
        }
        periods += 1;
        let (reward, reached) = match judge.as_mut() {
            None => (
                frame_reward(&frame),
                frame.reward.cause == Cause::TargetReached,
            ),
            Some(j) => {
                let r = j.judge(&SensorView::from(&frame.readings));
                (r.value as f32, r.cause == Cause::TargetReached)
            }
        };
        let action = match received(&mut hold, &frame) {
            Filled::Fresh(input) => controller.act(&input, reward, reached)?,
            Filled::Held { input, .. } => {
                result.held_periods += 1;
                controller.act(&input, reward, reached)?
            }
            Filled::Missing { .. } => {
                result.stopped_periods += 1;
                Action::default()
            }
        };
        let report = session.apply(action_command(action))?;
        let started = report
            .events
            .iter()
            .any(|e| matches!(e, Event::Started { .. }));
        for e in report.events {
            match e {
                Event::Ended { outcome, stats, .. } => {
                    if let Some(mut rec) = current.take() {
                        rec.outcome = Some(outcome);
                        rec.duration = stats.elapsed;
                        rec.path_length = stats.path_length;
                        rec.straight_line_distance = stats.straight_line_distance;
                        result.episodes.push(rec);
                    }
                }
                Event::Started { .. } => current = open_record(&e),
                Event::Truncated { stats: s, .. } => {
                    if let Some(mut rec) = current.take() {
                        rec.duration = s.elapsed;
                        rec.path_length = s.path_length;
                        rec.straight_line_distance = s.straight_line_distance;
                        result.episodes.push(rec);
                    }
                }
                Event::Finished => {}
            }
        }
        if started && let Some(j) = judge.as_mut() {
            j.reset();
        }
        if started && let Some(hook) = hook.as_deref_mut() {
            let progress = checkpoint::ProgressRef {
                t0_ns: t0,
                result: &result,
                current: current.as_ref(),
                periods,
                next_weights_ns: next_weights,
                hold: hold.state(),
            };
            hook(session, controller, progress)?;
        }
    }
    if let Some(mut records) = controller.take_records() {
        result.raster = records
            .rasters
            .drain(..)
            .rev()
            .find(|(p, _)| *p == phase)
            .map(|(_, r)| r);
        result.first_reward = records.first_reward;
    }
    result.sim_seconds = (session.time_ns() - t0) as f64 * 1e-9;
    Ok(result)
}

pub(crate) fn open_record(e: &Event) -> Option<EpisodeRecord> {
    match e {
        Event::Started {
            episode,
            scenario_seed,
            ..
        } => Some(EpisodeRecord {
            episode: *episode,
            scenario_seed: *scenario_seed,
            outcome: None,
            duration: 0.0,
            path_length: 0.0,
            straight_line_distance: 0.0,
            trajectory: Vec::new(),
        }),
        _ => None,
    }
}

/// Everything the experiment needs besides the controller.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The world.
    pub world: WorldConfig,
    /// The ground-truth reward rule.
    pub reward: RewardConfig,
    /// The reward node's rule, judged on the sensor readings when training's
    /// teacher is [`Teacher::Sensors`] (unused otherwise).
    pub sensor_rule: Option<SensorRewardConfig>,
    /// Control period and noise seed.
    pub session: SessionConfig,
    /// The protocol.
    pub protocol: Protocol,
}

impl Setup {
    /// The judge that rewards training: `None` for the ground truth, the
    /// reward node's rule for [`Teacher::Sensors`].
    pub fn training_judge(&self) -> Result<Option<SensorJudge>, ExperimentError> {
        match self.protocol.train.teacher {
            Teacher::GroundTruth => Ok(None),
            Teacher::Sensors => {
                let rule = self.sensor_rule.clone().ok_or(ExperimentError::Protocol {
                    field: "train.teacher",
                    message: "is sensors, but the setup has no reward node rule".into(),
                })?;
                SensorJudge::new(rule)
                    .map(Some)
                    .map_err(|e| ExperimentError::Protocol {
                        field: "train.teacher",
                        message: format!("the reward node's rule: {e}"),
                    })
            }
        }
    }
}

/// Both phases' results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentResult {
    /// The controller's name.
    pub controller: String,
    /// Training (empty for controllers that do not learn).
    pub train: PhaseResult,
    /// Testing.
    pub test: PhaseResult,
}

/// Trains (if `learns`) and tests `controller` per the protocol.
pub fn run_experiment(
    setup: &Setup,
    controller: &mut dyn Controller,
    learns: bool,
) -> Result<ExperimentResult, ExperimentError> {
    checkpoint::run_experiment_checkpointed(setup, controller, learns, None, None)
}
