//! Training checkpoints: the experiment stops (or is killed) and goes on
//! later with exactly the results it would have had.
//!
//! A checkpoint is taken at a training episode's start (right after its
//! `Started` event, before its first frame), when the policy says one is
//! due ([`CheckpointPolicy`]: every N episodes and/or every S simulated
//! seconds since the last one) and the controller can save its state then
//! ([`Controller::save_state`]; the brain cannot while a raster window is
//! open, and the checkpoint then waits for the next episode start). It
//! holds everything the rest of the run depends on:
//!
//! - the session ([`SessionMark`]: episode, time, budget, fault generator,
//!   sensing-latency queue; the episode's world is regenerated from its
//!   seeds);
//! - the controller's state ([`Controller::save_state`]);
//! - the training phase's progress ([`PhaseProgress`]: the episodes and
//!   weight samples recorded so far, the episode just opened, the
//!   trajectory and weight-sample clocks);
//! - the policy's own clock (the last checkpoint's episode and time), so
//!   that a resumed run checkpoints where the straight one does;
//! - the whole setup (world, reward, session, protocol) and the
//!   controller's name, to refuse resuming under another config.
//!
//! Resuming ([`run_experiment_checkpointed`] with `resume`) rebuilds the
//! session and the controller, finishes training and runs the test phase:
//! the [`ExperimentResult`] equals, bit for bit, that of the run the
//! checkpoint was taken from.
//!
//! # Format
//!
//! [`TrainCheckpoint::encode`] gives the payload: a u64 (LE) length, that
//! many bytes of JSON (the header: setup, controller name, session mark,
//! progress, policy clock; floats round-trip exactly with `serde_json`'s
//! `float_roundtrip`), then the controller's state bytes (their own
//! envelope). Files wrap the payload in a [`snn_nav_persist`] envelope of
//! kind [`CHECKPOINT_KIND`], version [`CHECKPOINT_VERSION`] (a
//! `CheckpointStore` does it), so a torn or corrupt file is detected.

use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};
use snn_nav_brain::{HoldState, Phase, SensorHold};
use snn_nav_reward::{RewardConfig, SensorRewardConfig};
use snn_nav_session::{Event, ScenarioSource, Session, SessionConfig, SessionMark};
use snn_nav_world::WorldConfig;

use crate::{
    Controller, EpisodeRecord, ExperimentError, ExperimentResult, PhaseResult, Protocol, Setup,
    continue_phase, open_record, run_phase,
};

/// Envelope kind of a training checkpoint file.
pub const CHECKPOINT_KIND: &str = "snn-nav experiment checkpoint";
/// Format version of training checkpoints this build reads and writes.
pub const CHECKPOINT_VERSION: u32 = 1;

/// When training checkpoints are due (both zero: never). A due
/// checkpoint is written at the first episode start where the controller
/// can save its state.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointPolicy {
    /// Episodes since the last checkpoint (or the phase start); 0: off.
    pub every_episodes: u32,
    /// Simulated seconds since the last checkpoint (or the phase start);
    /// 0: off.
    pub every_sim_seconds: f64,
}

impl CheckpointPolicy {
    fn due(&self, last: &CheckpointAt, episode: u32, time_ns: u64) -> bool {
        let by_episodes =
            self.every_episodes > 0 && episode.saturating_sub(last.episode) >= self.every_episodes;
        let every_ns = (self.every_sim_seconds * 1e9).round();
        let by_time =
            self.every_sim_seconds > 0.0 && time_ns.saturating_sub(last.time_ns) as f64 >= every_ns;
        by_episodes || by_time
    }
}

/// The episode start and time of the last checkpoint (or of the phase's
/// start), the policy's clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointAt {
    /// Episode index within the phase.
    pub episode: u32,
    /// Session time (ns).
    pub time_ns: u64,
}

/// Where a phase stands at an episode start: what [`continue_phase`]
/// goes on from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseProgress {
    /// Session time at the phase's start (ns).
    pub t0_ns: u64,
    /// What the phase has recorded so far (episodes, weight samples).
    pub result: PhaseResult,
    /// The episode just started, as recorded so far.
    pub current: Option<EpisodeRecord>,
    /// Control periods run in the phase (the trajectory clock).
    pub periods: u64,
    /// Session time of the next weight sample (ns).
    pub next_weights_ns: u64,
    /// The readings held for lost sensor messages.
    pub hold: HoldState,
}

impl PhaseProgress {
    /// A phase whose first episode has just `started` at `t0_ns`, holding
    /// lost readings for `hold_periods` periods.
    pub fn start(t0_ns: u64, started: &Event, hold_periods: u32) -> Self {
        Self {
            t0_ns,
            result: PhaseResult::default(),
            current: open_record(started),
            periods: 0,
            next_weights_ns: t0_ns,
            hold: SensorHold::new(hold_periods).state(),
        }
    }
}

/// [`PhaseProgress`] borrowed from a running phase (serialises the same).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ProgressRef<'a> {
    /// Session time at the phase's start (ns).
    pub t0_ns: u64,
    /// What the phase has recorded so far.
    pub result: &'a PhaseResult,
    /// The episode just started.
    pub current: Option<&'a EpisodeRecord>,
    /// Control periods run in the phase.
    pub periods: u64,
    /// Session time of the next weight sample (ns).
    pub next_weights_ns: u64,
    /// The readings held for lost sensor messages.
    pub hold: HoldState,
}

#[derive(Serialize)]
struct SetupRef<'a> {
    world: &'a WorldConfig,
    reward: &'a RewardConfig,
    sensor_rule: &'a Option<SensorRewardConfig>,
    session: &'a SessionConfig,
    protocol: &'a Protocol,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct SetupOwned {
    world: WorldConfig,
    reward: RewardConfig,
    #[serde(default)]
    sensor_rule: Option<SensorRewardConfig>,
    session: SessionConfig,
    protocol: Protocol,
}

#[derive(Serialize)]
struct HeaderRef<'a> {
    controller: &'a str,
    setup: SetupRef<'a>,
    mark: &'a SessionMark,
    progress: ProgressRef<'a>,
    last: CheckpointAt,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    controller: String,
    setup: SetupOwned,
    mark: SessionMark,
    progress: PhaseProgress,
    last: CheckpointAt,
}

/// A decoded training checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainCheckpoint {
    /// The controller's name.
    pub controller: String,
    /// The session at the episode start.
    pub mark: SessionMark,
    /// The training phase's progress.
    pub progress: PhaseProgress,
    /// This checkpoint's own episode and time (the policy's clock).
    pub last: CheckpointAt,
    /// The controller's state ([`Controller::save_state`]).
    pub controller_state: Vec<u8>,
    setup: SetupOwned,
}

fn encode(
    setup: &Setup,
    controller: &str,
    mark: &SessionMark,
    progress: ProgressRef<'_>,
    last: CheckpointAt,
    state: &[u8],
) -> Vec<u8> {
    let header = HeaderRef {
        controller,
        setup: SetupRef {
            world: &setup.world,
            reward: &setup.reward,
            sensor_rule: &setup.sensor_rule,
            session: &setup.session,
            protocol: &setup.protocol,
        },
        mark,
        progress,
        last,
    };
    let json = serde_json::to_vec(&header).expect("a checkpoint header serialises");
    let mut out = Vec::with_capacity(8 + json.len() + state.len());
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    out.extend_from_slice(state);
    out
}

impl TrainCheckpoint {
    /// The payload bytes (see the module docs).
    pub fn encode(&self) -> Vec<u8> {
        let setup = Setup {
            world: self.setup.world.clone(),
            reward: self.setup.reward.clone(),
            sensor_rule: self.setup.sensor_rule.clone(),
            session: self.setup.session.clone(),
            protocol: self.setup.protocol.clone(),
        };
        let p = &self.progress;
        let progress = ProgressRef {
            t0_ns: p.t0_ns,
            result: &p.result,
            current: p.current.as_ref(),
            periods: p.periods,
            next_weights_ns: p.next_weights_ns,
            hold: p.hold,
        };
        encode(
            &setup,
            &self.controller,
            &self.mark,
            progress,
            self.last,
            &self.controller_state,
        )
    }

    /// Reads [`TrainCheckpoint::encode`]'s bytes; malformed bytes are an
    /// error, never a panic.
    pub fn decode(payload: &[u8]) -> Result<Self, ExperimentError> {
        let bad = |m: String| ExperimentError::Checkpoint(m);
        let (len, rest) = payload
            .split_at_checked(8)
            .ok_or_else(|| bad("truncated before the header length".into()))?;
        let len = u64::from_le_bytes(len.try_into().expect("8 bytes"));
        let (json, state) = usize::try_from(len)
            .ok()
            .and_then(|n| rest.split_at_checked(n))
            .ok_or_else(|| bad(format!("header of {len} bytes truncated")))?;
        let h: Header = serde_json::from_slice(json).map_err(ExperimentError::CheckpointHeader)?;
        Ok(Self {
            controller: h.controller,
            mark: h.mark,
            progress: h.progress,
            last: h.last,
            controller_state: state.to_vec(),
            setup: h.setup,
        })
    }

    /// The training episode this checkpoint resumes at.
    pub fn episode(&self) -> u32 {
        self.mark.episode
    }

    /// Simulated training seconds done when it was taken.
    pub fn train_seconds(&self) -> f64 {
        let steps = self.mark.time_steps as f64 * self.setup.world.physics.dt;
        steps - self.progress.t0_ns as f64 * 1e-9
    }

    fn check(&self, setup: &Setup, controller: &str) -> Result<(), ExperimentError> {
        let s = &self.setup;
        let differs = [
            ("world", s.world != setup.world),
            ("reward", s.reward != setup.reward),
            ("reward node rule", s.sensor_rule != setup.sensor_rule),
            ("session", s.session != setup.session),
            ("protocol", s.protocol != setup.protocol),
            ("controller", self.controller != controller),
        ];
        if let Some((what, _)) = differs.iter().find(|(_, d)| *d) {
            return Err(ExperimentError::Checkpoint(format!(
                "it was taken with another {what} config than this run's; resume with the same \
                 parameters (controller {:?}, this run's {controller:?})",
                self.controller
            )));
        }
        Ok(())
    }
}

/// Where training checkpoints go and when.
pub struct Checkpoints<'a> {
    /// When they are due.
    pub policy: CheckpointPolicy,
    /// Receives each checkpoint's payload ([`TrainCheckpoint::encode`]),
    /// e.g. to a `snn_nav_persist::CheckpointStore`. An error stops the
    /// run.
    pub sink: &'a mut dyn FnMut(&[u8]) -> Result<(), ExperimentError>,
    /// When set (by a signal handler, say), the next episode start where
    /// the controller can save writes a checkpoint whether due or not, and
    /// the run stops with [`ExperimentError::Stopped`].
    pub stop: Option<&'a AtomicBool>,
}

/// [`run_experiment`](crate::run_experiment), writing training
/// checkpoints to `checkpoints` and, with `resume` (a payload from such a
/// sink), going on from that checkpoint instead of starting afresh.
/// `controller` must be built as for the original run (same config); its
/// state is then replaced by the checkpoint's.
pub fn run_experiment_checkpointed(
    setup: &Setup,
    controller: &mut dyn Controller,
    learns: bool,
    checkpoints: Option<Checkpoints<'_>>,
    resume: Option<&[u8]>,
) -> Result<ExperimentResult, ExperimentError> {
    setup.protocol.validate()?;
    let p = &setup.protocol;
    let first = ScenarioSource::Generated {
        seed: p.train.scenario_seed,
        episodes: None,
    };
    let name = controller.name();
    let (mut session, train) = match resume {
        None => {
            let (mut session, _) = Session::new(
                setup.world.clone(),
                setup.reward.clone(),
                &setup.session,
                first.clone(),
            )?;
            let train = if learns {
                controller.set_phase(Phase::Train)?;
                let started = session.begin_with_budget(first, Some(p.train.sim_seconds))?;
                let progress =
                    PhaseProgress::start(session.time_ns(), &started, controller.hold_periods());
                let last = CheckpointAt {
                    episode: 0,
                    time_ns: session.time_ns(),
                };
                train_phase(setup, &mut session, controller, progress, last, checkpoints)?
            } else {
                PhaseResult::default()
            };
            (session, train)
        }
        Some(payload) => {
            if !learns {
                return Err(ExperimentError::Checkpoint(
                    "only a training phase can be resumed".into(),
                ));
            }
            let ck = TrainCheckpoint::decode(payload)?;
            ck.check(setup, &name)?;
            controller.load_state(&ck.controller_state)?;
            let mut session = Session::resume(
                setup.world.clone(),
                setup.reward.clone(),
                &setup.session,
                ck.mark,
            )?;
            let train = train_phase(
                setup,
                &mut session,
                controller,
                ck.progress,
                ck.last,
                checkpoints,
            )?;
            (session, train)
        }
    };
    session.set_episode_timeout(p.test.timeout_in(setup.world.episode.timeout))?;
    let test = run_phase(
        &mut session,
        controller,
        Phase::Test,
        ScenarioSource::Generated {
            seed: p.test.scenario_seed,
            episodes: Some(p.test.episodes),
        },
        None,
        &p.record,
    )?;
    Ok(ExperimentResult {
        controller: name,
        train,
        test,
    })
}

/// The training phase from `progress`, checkpointing per `checkpoints`.
fn train_phase(
    setup: &Setup,
    session: &mut Session,
    controller: &mut dyn Controller,
    progress: PhaseProgress,
    mut last: CheckpointAt,
    checkpoints: Option<Checkpoints<'_>>,
) -> Result<PhaseResult, ExperimentError> {
    let record = &setup.protocol.record;
    let judge = setup.training_judge()?;
    let Some(Checkpoints { policy, sink, stop }) = checkpoints else {
        return continue_phase(
            session,
            controller,
            Phase::Train,
            progress,
            record,
            None,
            judge,
        );
    };
    let name = controller.name();
    let mut hook = |s: &Session, c: &mut dyn Controller, progress: ProgressRef<'_>| {
        let stopping = stop.is_some_and(|f| f.load(Ordering::Relaxed));
        if !stopping && !policy.due(&last, s.episode(), s.time_ns()) {
            return Ok(());
        }
        let Some(state) = c.save_state() else {
            return Ok(());
        };
        let mark = s.mark()?;
        let at = CheckpointAt {
            episode: s.episode(),
            time_ns: s.time_ns(),
        };
        sink(&encode(setup, &name, &mark, progress, at, &state))?;
        last = at;
        if stopping {
            return Err(ExperimentError::Stopped {
                episode: at.episode,
            });
        }
        Ok(())
    };
    continue_phase(
        session,
        controller,
        Phase::Train,
        progress,
        record,
        Some(&mut hook),
        judge,
    )
}
