//! Episodes over the world, one control period at a time.
//!
//! A [`Session`] owns the world and walks it through a sequence of
//! episodes. It is the simulator node's core (the node only translates
//! frames to topics and commands from topics) and the in-process
//! experiment's, so that both produce the same outcomes from the same seeds.
//!
//! The protocol, per control period (10 ms by default):
//!
//! 1. [`Session::frame`] gives the current frame: sensor readings at the
//!    current pose, ground truth, the reward judged for the period that just
//!    ended, and whether the episode has just ended (`terminal`).
//! 2. The controller answers with a [`Command`]; [`Session::apply`] applies
//!    it and advances the world by one control period (physics steps of
//!    `world.physics.dt`, stopping at an outcome).
//! 3. When a period ends the episode (reached, collided, timed out), the next
//!    frame is *terminal*: it shows the final pose and carries the outcome's
//!    reward, so the controller sees the consequence of what it did. The
//!    command answering a terminal frame is not applied: that `apply` starts
//!    the next episode instead, whose first frame comes next.
//!
//! Simulated time runs on across episodes (one period per `apply`, terminal
//! ones included), so stamps never repeat or go back.

use serde::{Deserialize, Serialize};
use snn_nav_reward::{GroundTruthJudge, Reward, RewardConfig, RewardConfigError};
use snn_nav_world::{
    ColourReading, CommandError, EpisodeStats, GroundTruth, Outcome, Pose2, RangeReading, Rgba,
    Scenario, ScenarioError, ScenarioSet, SensorReadings, WheelSpeeds, World, WorldConfig,
    WorldError,
};

/// Why a session could not be set up or go on.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// The control period is not a positive whole number of physics steps.
    #[error("control_period {period} s must be a positive multiple of world.physics.dt ({dt} s)")]
    ControlPeriod {
        /// The period asked for.
        period: f64,
        /// The physics step.
        dt: f64,
    },
    /// A scenario could not be generated or is invalid.
    #[error("episode {episode}: {source}")]
    Scenario {
        /// The episode concerned.
        episode: u32,
        /// Why.
        source: ScenarioError,
    },
    /// The world refused its config or scenario.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The reward config is invalid.
    #[error(transparent)]
    Reward(#[from] RewardConfigError),
    /// A replayed scenario set is empty.
    #[error("the scenario set is empty")]
    EmptyScenarioSet,
    /// The fault config is invalid.
    #[error("{0}")]
    Faults(String),
    /// A [`SessionMark`] cannot be taken now or does not fit this config.
    #[error("session mark: {0}")]
    Mark(String),
}

/// Where each episode's scenario comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScenarioSource {
    /// Drawn from the world config: episode `i` uses seed
    /// [`episode_seed`]`(seed, i)`. `episodes: None` runs without end.
    Generated {
        /// The sequence's seed.
        seed: u64,
        /// How many episodes, or unbounded.
        episodes: Option<u32>,
    },
    /// Replayed from a saved set, one scenario per episode, in order.
    Replay(ScenarioSet),
}

/// The seed of episode `i` of a generated sequence (SplitMix64 of the
/// sequence seed and the index, so neighbouring episodes are unrelated).
pub fn episode_seed(seed: u64, i: u32) -> u64 {
    let mut z = seed ^ (u64::from(i).wrapping_add(1)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The sensor-noise seed of an episode: from the session's noise seed and
/// the scenario's own seed (so that two phases replaying different
/// scenarios never share noise), or the episode index when the scenario
/// has no seed.
fn noise_seed(noise_seed: u64, scenario_seed: Option<u64>, i: u32) -> u64 {
    episode_seed(noise_seed ^ scenario_seed.unwrap_or(u64::from(i)), i)
}

/// A wheel command, as the simulator node receives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Body velocity: linear (m/s, +x forward) and angular (rad/s, CCW).
    Twist {
        /// m/s.
        linear: f64,
        /// rad/s.
        angular: f64,
    },
    /// Per-wheel angular speeds (rad/s).
    Wheels(WheelSpeeds),
    /// Stop both wheels.
    Stop,
}

/// Everything the simulator publishes for one control period.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Simulated time since the session began, in physics steps.
    pub time_steps: u64,
    /// Simulated time since the session began (ns).
    pub time_ns: u64,
    /// The episode this frame belongs to (0-based).
    pub episode: u32,
    /// Sensor readings at the current pose.
    pub readings: SensorReadings,
    /// Ground-truth pose in the arena (odom) frame.
    pub pose: Pose2,
    /// Body velocity (m/s, rad/s).
    pub twist: (f64, f64),
    /// Ground truth at the current pose.
    pub ground_truth: GroundTruth,
    /// The reward judged for the period that ended with this frame.
    pub reward: Reward,
    /// Set when the period that ended with this frame ended the episode.
    pub terminal: Option<Outcome>,
    /// Sensor messages of this frame that are lost (fault injection).
    pub lost: Lost,
}

/// What happened to the episode sequence during an [`Session::apply`].
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// An episode began.
    Started {
        /// Its index.
        episode: u32,
        /// The scenario's seed, if it has one.
        scenario_seed: Option<u64>,
        /// The start pose.
        start: Pose2,
        /// The target's position.
        target: [f64; 2],
    },
    /// An episode ended.
    Ended {
        /// Its index.
        episode: u32,
        /// How.
        outcome: Outcome,
        /// Its statistics.
        stats: EpisodeStats,
        /// The scenario's seed, if it has one.
        scenario_seed: Option<u64>,
        /// Robot centre to target centre at the end (m).
        distance_to_target: f64,
    },
    /// The time budget ran out in the middle of an episode, which is
    /// abandoned (it has no outcome and no `Ended` event).
    Truncated {
        /// Its index.
        episode: u32,
        /// Its statistics so far.
        stats: EpisodeStats,
        /// The scenario's seed, if it has one.
        scenario_seed: Option<u64>,
        /// Robot centre to target centre at the cut (m).
        distance_to_target: f64,
    },
    /// The sequence is over (last episode ended, or the time budget ran
    /// out): no more frames.
    Finished,
}

/// What an [`Session::apply`] reports besides events.
#[derive(Debug, Clone, Default)]
pub struct ApplyReport {
    /// Sequence events, in order.
    pub events: Vec<Event>,
    /// The command was clamped to the robot's limits.
    pub clamped: bool,
    /// The command was refused (non-finite); the robot was stopped.
    pub refused: Option<CommandError>,
}

/// Session parameters besides the world's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SessionConfig {
    /// Control period (s): sensors are published and commands applied once
    /// per period.
    pub control_period: f64,
    /// Seed of the sensor-noise generators (episode `i` uses
    /// `episode_seed(noise_seed, i)`).
    pub noise_seed: u64,
    /// Faults injected into the sensor stream (none by default).
    #[serde(default)]
    pub faults: FaultConfig,
}

/// Faults injected between the world and the controller, for robustness
/// experiments: lost sensor messages and stale readings.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultConfig {
    /// Probability in [0, 1) that each of a frame's four sensor messages
    /// is lost (independently; the simulator node does not publish it).
    pub sensor_drop: f64,
    /// Readings are this many control periods old (a sensing latency).
    pub sensor_delay: u32,
    /// Seed of the loss draws.
    pub seed: u64,
}

impl FaultConfig {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), SessionError> {
        if !(self.sensor_drop.is_finite() && (0.0..1.0).contains(&self.sensor_drop)) {
            return Err(SessionError::Faults(format!(
                "faults.sensor_drop must be in [0, 1), got {}",
                self.sensor_drop
            )));
        }
        if self.sensor_delay > 1000 {
            return Err(SessionError::Faults(format!(
                "faults.sensor_delay must be at most 1000 periods, got {}",
                self.sensor_delay
            )));
        }
        Ok(())
    }
}

/// Which of a frame's sensor messages are lost: ultrasonic left, right,
/// colour left, right.
pub type Lost = [bool; 4];

/// The episode sequence over one world.
pub struct Session {
    source: ScenarioSource,
    noise_seed: u64,
    steps_per_period: u32,
    dt_ns: u64,
    judge: GroundTruthJudge,
    world: World,
    episode: u32,
    scenario_seed: Option<u64>,
    time_steps: u64,
    reward: Reward,
    terminal: Option<Outcome>,
    finished: bool,
    budget_end: Option<u64>,
    faults: FaultConfig,
    fault_rng: u64,
    history: std::collections::VecDeque<SensorReadings>,
    cached: Option<Frame>,
    /// Set when an episode has just started and nothing of it has been
    /// sensed or run yet: the only moment a [`SessionMark`] is taken.
    fresh: bool,
}

/// Where a session stands right after an episode has started, before its
/// first frame: enough to rebuild the session exactly ([`Session::mark`],
/// [`Session::resume`]). The episode's world is not stored: it is
/// regenerated from the episode's scenario and noise seed, as the session
/// itself does at every episode start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SessionMark {
    /// The episode that has just started.
    pub episode: u32,
    /// Simulated time (physics steps).
    pub time_steps: u64,
    /// End of the sequence's time budget (physics steps), if any.
    pub budget_end: Option<u64>,
    /// State of the sensor-loss generator.
    pub fault_rng: u64,
    /// The episode sequence.
    pub source: ScenarioSource,
    /// The sensing-latency queue, oldest first, as [`reading_bits`]: with
    /// `faults.sensor_delay > 0` an episode's first frames carry the
    /// previous episode's last readings, so the queue is part of the state.
    pub history: Vec<[u32; 18]>,
    /// The session's noise seed and physics steps per control period, to
    /// refuse resuming under another config.
    pub noise_seed: u64,
    /// Physics steps per control period.
    pub steps_per_period: u32,
}

/// A reading's f32 fields as bits (ranges may be infinite, which JSON
/// cannot carry): per ultrasonic sensor range, min, max, field of view;
/// per colour sensor r, g, b, a, intensity.
pub fn reading_bits(r: &SensorReadings) -> [u32; 18] {
    let mut out = [0u32; 18];
    for (k, u) in r.ultrasonic.iter().enumerate() {
        out[4 * k..4 * k + 4].copy_from_slice(
            &[u.range, u.min_range, u.max_range, u.field_of_view].map(f32::to_bits),
        );
    }
    for (k, c) in r.colour.iter().enumerate() {
        let x = &c.colour;
        out[8 + 5 * k..13 + 5 * k]
            .copy_from_slice(&[x.r, x.g, x.b, x.a, c.intensity].map(f32::to_bits));
    }
    out
}

/// The inverse of [`reading_bits`].
pub fn reading_from_bits(b: &[u32; 18]) -> SensorReadings {
    let f = |i: usize| f32::from_bits(b[i]);
    SensorReadings {
        ultrasonic: [0, 1].map(|k| RangeReading {
            range: f(4 * k),
            min_range: f(4 * k + 1),
            max_range: f(4 * k + 2),
            field_of_view: f(4 * k + 3),
        }),
        colour: [0, 1].map(|k| ColourReading {
            colour: Rgba {
                r: f(8 + 5 * k),
                g: f(9 + 5 * k),
                b: f(10 + 5 * k),
                a: f(11 + 5 * k),
            },
            intensity: f(12 + 5 * k),
        }),
    }
}

/// One draw in [0, 1) from a SplitMix64 state (the loss draws).
fn next_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

impl Session {
    /// A session whose first episode has started; its `Started` event is
    /// returned beside it.
    pub fn new(
        world_cfg: WorldConfig,
        reward_cfg: RewardConfig,
        cfg: &SessionConfig,
        source: ScenarioSource,
    ) -> Result<(Self, Event), SessionError> {
        let s = Self::at_episode(world_cfg, reward_cfg, cfg, source, 0)?;
        let started = s.started_event();
        Ok((s, started))
    }

    /// A session whose episode `episode` of `source` has just started (the
    /// same state as [`Session::new`] for 0, or as the session after that
    /// episode's `Started` event, time and faults aside).
    fn at_episode(
        world_cfg: WorldConfig,
        reward_cfg: RewardConfig,
        cfg: &SessionConfig,
        source: ScenarioSource,
        episode: u32,
    ) -> Result<Self, SessionError> {
        let dt = world_cfg.physics.dt;
        let ratio = cfg.control_period / dt;
        let steps = ratio.round();
        if !(cfg.control_period.is_finite() && steps >= 1.0 && (ratio - steps).abs() < 1e-9 * ratio)
        {
            return Err(SessionError::ControlPeriod {
                period: cfg.control_period,
                dt,
            });
        }
        if let ScenarioSource::Replay(set) = &source
            && set.scenarios.is_empty()
        {
            return Err(SessionError::EmptyScenarioSet);
        }
        cfg.faults.validate()?;
        let judge = GroundTruthJudge::new(reward_cfg)?;
        let (scenario, scenario_seed) = Self::scenario_for(&world_cfg, &source, episode)?;
        let world = World::new(
            &world_cfg,
            scenario,
            noise_seed(cfg.noise_seed, scenario_seed, episode),
        )?;
        let mut s = Self {
            dt_ns: (dt * 1e9).round() as u64,
            source,
            noise_seed: cfg.noise_seed,
            steps_per_period: steps as u32,
            judge,
            world,
            episode,
            scenario_seed,
            time_steps: 0,
            reward: Reward::NONE,
            terminal: None,
            finished: false,
            budget_end: None,
            fault_rng: cfg.faults.seed,
            faults: cfg.faults.clone(),
            history: std::collections::VecDeque::new(),
            cached: None,
            fresh: true,
        };
        s.judge.reset();
        let seen = s.target_seen();
        let _ = s.judge.judge(&s.world.ground_truth(), None, seen);
        Ok(s)
    }

    /// Where the session stands, to [`resume`](Session::resume) it later.
    /// Only right after an episode has started (after its `Started` event,
    /// before its first [`frame`](Session::frame)); an error otherwise.
    pub fn mark(&self) -> Result<SessionMark, SessionError> {
        if !self.fresh || self.finished || self.terminal.is_some() {
            return Err(SessionError::Mark(format!(
                "episode {} is under way: a mark is taken only right after an episode starts",
                self.episode
            )));
        }
        Ok(SessionMark {
            episode: self.episode,
            time_steps: self.time_steps,
            budget_end: self.budget_end,
            fault_rng: self.fault_rng,
            source: self.source.clone(),
            history: self.history.iter().map(reading_bits).collect(),
            noise_seed: self.noise_seed,
            steps_per_period: self.steps_per_period,
        })
    }

    /// The session at `mark`, under the config it was taken with: it goes
    /// on exactly as the marked session would have. A mark of another
    /// noise seed or control period, or an episode the source does not
    /// have, is an error.
    pub fn resume(
        world_cfg: WorldConfig,
        reward_cfg: RewardConfig,
        cfg: &SessionConfig,
        mark: SessionMark,
    ) -> Result<Self, SessionError> {
        let SessionMark {
            episode,
            time_steps,
            budget_end,
            fault_rng,
            source,
            history,
            noise_seed,
            steps_per_period,
        } = mark;
        let count = match &source {
            ScenarioSource::Generated { episodes, .. } => *episodes,
            ScenarioSource::Replay(set) => Some(set.scenarios.len() as u32),
        };
        if count.is_some_and(|n| episode >= n) {
            return Err(SessionError::Mark(format!(
                "episode {episode} is past the sequence's {} episodes",
                count.unwrap_or(0)
            )));
        }
        if history.len() > cfg.faults.sensor_delay as usize + 1 {
            return Err(SessionError::Mark(format!(
                "{} queued readings, more than faults.sensor_delay = {} allows",
                history.len(),
                cfg.faults.sensor_delay
            )));
        }
        let mut s = Self::at_episode(world_cfg, reward_cfg, cfg, source, episode)?;
        if (noise_seed, steps_per_period) != (s.noise_seed, s.steps_per_period) {
            return Err(SessionError::Mark(format!(
                "taken with noise_seed {noise_seed} and {steps_per_period} steps per period, \
                 configured {} and {}",
                s.noise_seed, s.steps_per_period
            )));
        }
        s.time_steps = time_steps;
        s.budget_end = budget_end;
        s.fault_rng = fault_rng;
        s.history = history.iter().map(reading_from_bits).collect();
        Ok(s)
    }

    fn scenario_for(
        cfg: &WorldConfig,
        source: &ScenarioSource,
        i: u32,
    ) -> Result<(Scenario, Option<u64>), SessionError> {
        let err = |source| SessionError::Scenario { episode: i, source };
        match source {
            ScenarioSource::Generated { seed, .. } => {
                let s = episode_seed(*seed, i);
                Ok((Scenario::generate(cfg, s).map_err(err)?, Some(s)))
            }
            ScenarioSource::Replay(set) => {
                let sc = set.scenarios[i as usize].clone();
                sc.validate(cfg).map_err(err)?;
                let seed = sc.seed;
                Ok((sc, seed))
            }
        }
    }

    fn episode_count(&self) -> Option<u32> {
        match &self.source {
            ScenarioSource::Generated { episodes, .. } => *episodes,
            ScenarioSource::Replay(set) => Some(set.scenarios.len() as u32),
        }
    }

    fn started_event(&self) -> Event {
        let sc = self.world.scenario();
        Event::Started {
            episode: self.episode,
            scenario_seed: self.scenario_seed,
            start: sc.start,
            target: sc.target.position,
        }
    }

    /// Whether a colour sensor reports the target now (noise aside).
    fn target_seen(&mut self) -> bool {
        self.world.target_reported()
    }

    /// The current frame, or `None` once the last episode has ended.
    ///
    /// The frame of a period is computed once (sensor noise and fault draws
    /// included): asking again before [`Session::apply`] gives the same.
    pub fn frame(&mut self) -> Option<Frame> {
        if self.finished {
            return None;
        }
        if let Some(f) = &self.cached
            && f.time_steps == self.time_steps
        {
            return Some(f.clone());
        }
        let (v, w) = self.world.body_twist();
        let now = self.world.sense();
        // Sensing latency: the readings of `sensor_delay` periods ago (the
        // oldest available at an episode's start).
        self.history.push_back(now);
        while self.history.len() > self.faults.sensor_delay as usize + 1 {
            self.history.pop_front();
        }
        let readings = *self.history.front().expect("just pushed");
        self.fresh = false;
        let mut lost = [false; 4];
        if self.faults.sensor_drop > 0.0 {
            for l in &mut lost {
                *l = next_unit(&mut self.fault_rng) < self.faults.sensor_drop;
            }
        }
        let f = Frame {
            time_steps: self.time_steps,
            time_ns: self.time_steps * self.dt_ns,
            episode: self.episode,
            readings,
            pose: self.world.pose(),
            twist: (v, w),
            ground_truth: self.world.ground_truth(),
            reward: self.reward,
            terminal: self.terminal,
            lost,
        };
        self.cached = Some(f.clone());
        Some(f)
    }

    /// Applies `cmd` and advances one control period (see the crate docs).
    pub fn apply(&mut self, cmd: Command) -> Result<ApplyReport, SessionError> {
        let mut report = ApplyReport::default();
        if self.finished {
            return Ok(report);
        }
        self.time_steps += u64::from(self.steps_per_period);
        if self.terminal.is_some() {
            self.next_episode(&mut report)?;
            return Ok(report);
        }
        let result = match cmd {
            Command::Twist { linear, angular } => self.world.set_twist(linear, angular),
            Command::Wheels(w) => self.world.set_wheel_speeds(w),
            Command::Stop => self.world.set_wheel_speeds(WheelSpeeds::ZERO),
        };
        match result {
            Ok(r) => report.clamped = r.clamped,
            Err(e) => report.refused = Some(e),
        }
        let outcome = self.world.advance(self.steps_per_period);
        let seen = self.target_seen();
        self.reward = self.judge.judge(&self.world.ground_truth(), outcome, seen);
        if let Some(outcome) = outcome {
            self.terminal = Some(outcome);
            report.events.push(Event::Ended {
                episode: self.episode,
                outcome,
                stats: self.world.stats(),
                scenario_seed: self.scenario_seed,
                distance_to_target: self.world.ground_truth().target_distance,
            });
        } else if self.budget_end.is_some_and(|end| self.time_steps >= end) {
            self.finished = true;
            report.events.push(Event::Truncated {
                episode: self.episode,
                stats: self.world.stats(),
                scenario_seed: self.scenario_seed,
                distance_to_target: self.world.ground_truth().target_distance,
            });
            report.events.push(Event::Finished);
        }
        Ok(report)
    }

    fn next_episode(&mut self, report: &mut ApplyReport) -> Result<(), SessionError> {
        self.terminal = None;
        self.reward = Reward::NONE;
        let next = self.episode + 1;
        let out_of_time = self.budget_end.is_some_and(|end| self.time_steps >= end);
        if out_of_time || self.episode_count().is_some_and(|n| next >= n) {
            self.finished = true;
            report.events.push(Event::Finished);
            return Ok(());
        }
        // Each episode's world is built from the current one's config
        // (`set_episode_timeout` included).
        let (scenario, seed) = Self::scenario_for(self.world.config(), &self.source, next)?;
        self.world = World::new(
            self.world.config(),
            scenario,
            noise_seed(self.noise_seed, seed, next),
        )?;
        self.episode = next;
        self.scenario_seed = seed;
        self.judge.reset();
        let seen = self.target_seen();
        let _ = self.judge.judge(&self.world.ground_truth(), None, seen);
        self.fresh = true;
        report.events.push(self.started_event());
        Ok(())
    }

    /// Sets the episode length (s) before an episode ends as timed out, for
    /// the episode in progress and later ones ([`World::set_timeout`]): the
    /// experiment's testing phase may give episodes another length than
    /// training. A value the world config would refuse is refused, naming
    /// `episode.timeout`; the session is then unchanged.
    pub fn set_episode_timeout(&mut self, timeout: f64) -> Result<(), SessionError> {
        self.world.set_timeout(timeout).map_err(WorldError::from)?;
        Ok(())
    }

    /// Starts a new episode sequence from `source`, at once (an episode in
    /// progress is abandoned without an `Ended` event). Simulated time runs
    /// on. Returns the first episode's `Started` event.
    pub fn begin(&mut self, source: ScenarioSource) -> Result<Event, SessionError> {
        self.begin_with_budget(source, None)
    }

    /// [`Session::begin`] with a budget of simulated time (s): once it is
    /// spent the sequence finishes at the next frame boundary, abandoning
    /// an episode in progress ([`Event::Truncated`]).
    pub fn begin_with_budget(
        &mut self,
        source: ScenarioSource,
        budget_s: Option<f64>,
    ) -> Result<Event, SessionError> {
        if let ScenarioSource::Replay(set) = &source
            && set.scenarios.is_empty()
        {
            return Err(SessionError::EmptyScenarioSet);
        }
        let (scenario, seed) = Self::scenario_for(self.world.config(), &source, 0)?;
        self.world
            .reset(scenario, noise_seed(self.noise_seed, seed, 0))?;
        self.source = source;
        self.episode = 0;
        self.scenario_seed = seed;
        self.terminal = None;
        self.reward = Reward::NONE;
        self.finished = false;
        self.budget_end =
            budget_s.map(|b| self.time_steps + (b / (self.dt_ns as f64 * 1e-9)).round() as u64);
        self.judge.reset();
        let seen = self.target_seen();
        let _ = self.judge.judge(&self.world.ground_truth(), None, seen);
        self.fresh = true;
        Ok(self.started_event())
    }

    /// Simulated time since the session began (ns).
    pub fn time_ns(&self) -> u64 {
        self.time_steps * self.dt_ns
    }

    /// The current world (read only).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The current episode index.
    pub fn episode(&self) -> u32 {
        self.episode
    }

    /// Whether the last episode has ended.
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// Physics steps per control period.
    pub fn steps_per_period(&self) -> u32 {
        self.steps_per_period
    }
}
