//! `snn-nav run`, the main job: the simulator and brain nodes in one
//! process, talking only over DDS (loopback, their own domain), in
//! lockstep; the training phase, then the testing phase on scenarios never
//! seen in training; the results table, JSON, CSV and figures.
//!
//! The launcher is a third participant: it starts each phase through the
//! simulator's handle (a time budget for training, an episode count for
//! testing), switches the brain's phase between them, and reads the
//! experiment off the topics: `episode` events for the outcomes, `odom` for
//! the trajectories, `brain/group_weights` for the weights over time. The
//! brain's recorder gives the rasters and the first-reward weight change.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context as _, bail};
use indicatif::{ProgressBar, ProgressStyle};
use ros2_client::NodeOptions;
use snn_nav_brain::Phase;
use snn_nav_brain_node::{BrainHandle, BrainNode};
use snn_nav_config::{BrainTimeMode, CmdVelType, Configs, TimeMode};
use snn_nav_experiment::{EpisodeRecord, ExperimentResult, GroupMeans, PhaseResult, WeightSample};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::msg::{EpisodeEvent, GroupWeights};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_record::{RecordOptions, RecordSummary, Recorder};
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::names::fully_qualified;
use snn_nav_ros::reader::Readers;
use snn_nav_ros::security::{self, SecurityOptions};
use snn_nav_ros::{DdsScope, RosNode, dds, qos};
use snn_nav_session::ScenarioSource;
use snn_nav_simulator_node::{Control, SimulatorHandle, SimulatorNode};
use snn_nav_spiking::Network;
use snn_nav_wire::episode::outcome_of_code;
use snn_nav_wire::odometry::planar_pose;
use snn_nav_wire::time::stamp_ns as stamp;
use tokio::sync::mpsc;

/// Default DDS domain of the launcher when `ROS_DOMAIN_ID` is unset: its
/// own, away from ROS 2's default 0.
pub const DEFAULT_DOMAIN: u16 = 77;

/// What the launcher hears on the topics.
#[derive(Debug, Default)]
struct Heard {
    events: Vec<EpisodeEvent>,
    odom: Vec<(u64, [f32; 3])>,
    weights: Vec<(u64, GroupMeans)>,
}

enum Msg {
    Event(EpisodeEvent),
    Odom(u64, [f32; 3]),
    Weights(GroupWeights),
    Bad(String),
}

/// The running nodes and the launcher's own participant.
pub struct Running {
    sim: SimulatorHandle,
    brain: BrainHandle,
    heard: Arc<Mutex<Heard>>,
    tasks: Vec<tokio::task::JoinHandle<anyhow::Result<()>>>,
    trajectory_every: u32,
    period_ns: u64,
    recorder: Option<Recorder>,
    _launcher: RosNode,
}

/// What a run does besides the experiment.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Record every topic into this MCAP file (`snn-nav run --record`).
    pub record: Option<PathBuf>,
    /// Serve the live view (Foxglove WebSocket) here (`snn-nav run
    /// --live`); port 0 picks a free one ([`Running::live_addr`]).
    pub live: Option<SocketAddr>,
}

/// Where the launcher puts its robot: a DDS domain, the interfaces DDS may
/// use, and a namespace (`/` or `/robot1`) so that several robots can
/// share one domain.
#[derive(Debug, Clone)]
pub struct Placement {
    /// DDS domain.
    pub domain: u16,
    /// Interfaces.
    pub scope: DdsScope,
    /// ROS namespace of all three nodes.
    pub namespace: String,
    /// DDS Security: off, or the keystore whose enclaves the nodes take
    /// (their fully qualified names: `/simulator`, `/brain`, and
    /// `/launcher` for the launcher's own listener).
    pub security: SecurityOptions,
}

impl Placement {
    /// Root namespace on loopback.
    pub fn loopback(domain: u16) -> Self {
        Self {
            domain,
            scope: DdsScope::Loopback,
            namespace: "/".into(),
            security: SecurityOptions::default(),
        }
    }

    /// The remap rules that keep a namespaced robot to itself: `/clock` is
    /// global in ROS 2, so a namespaced simulator publishes `clock` in its
    /// namespace instead.
    fn remaps(&self) -> Vec<RemapRule> {
        if self.namespace == "/" {
            Vec::new()
        } else {
            vec![RemapRule::parse("/clock:=clock").expect("valid rule")]
        }
    }
}

/// Brings up the two nodes and the launcher's listener.
pub async fn start(c: &Configs, place: &Placement) -> anyhow::Result<Running> {
    start_with(c, place, &RunOptions::default()).await
}

/// [`start`], and the recorder when `opts.record` names a file or
/// `opts.live` an address: it taps the nodes' publishers, so it has every
/// message from the first, and DDS carries no more than without it.
pub async fn start_with(
    c: &Configs,
    place: &Placement,
    opts: &RunOptions,
) -> anyhow::Result<Running> {
    let (domain, scope, ns) = (place.domain, &place.scope, place.namespace.as_str());
    // One file of both nodes, from the launcher's option, rather than a
    // file per node that would be silently ignored here.
    for (node, file) in [
        ("simulator", &c.sim.record),
        ("brain", &c.brain.node.record),
    ] {
        anyhow::ensure!(
            file.is_empty(),
            "{node}:record:={file}: the launcher records both nodes into one file with --record FILE"
        );
    }
    // Over DDS the brain hears the simulator's reward; the reward node's
    // rule teaches only in-process so far.
    anyhow::ensure!(
        c.launcher.protocol.train.teacher == snn_nav_experiment::Teacher::GroundTruth,
        "launcher:protocol.train.teacher:={:?}: snn-nav run teaches with the simulator's ground truth; \
         the reward node's rule (sensors) teaches in `snn-nav experiment` and `snn-nav sweep`",
        c.launcher.protocol.train.teacher
    );
    let mut sim_p = c.sim.clone();
    sim_p.time_mode = TimeMode::Lockstep;
    sim_p.episodes.autostart = false;
    let mut brain_p = c.brain.clone();
    brain_p.node.time_mode = BrainTimeMode::Lockstep;
    brain_p.node.phase = Phase::Train;
    brain_p.node.seed = c.launcher.seed;
    brain_p.node.record_raster_seconds = c.launcher.protocol.record.raster_seconds;
    brain_p.node.group_weights_period = c.launcher.protocol.record.weights_every;
    // The live raster for the view, unless the user chose a window.
    if (opts.record.is_some() || opts.live.is_some()) && brain_p.node.spike_raster_period == 0.0 {
        brain_p.node.spike_raster_period = 1.0;
    }

    let context = |node: &str| -> anyhow::Result<ros2_client::Context> {
        let enclave = fully_qualified(ns, node);
        let (ctx, _) = security::context(domain, scope, &place.security, &enclave)
            .with_context(|| format!("the {node} node's DDS participant"))?;
        Ok(ctx)
    };
    let sim_ctx = context("simulator")?;
    let brain_ctx = context("brain")?;
    let own_ctx = context("launcher")?;
    let mut me = RosNode::new(&own_ctx, ns, "launcher", place.remaps(), NodeOptions::new())?;
    // The recorder is fed by the nodes' publishers (a tap), not by DDS
    // readers of its own: it must exist before them.
    let (recorder, tap) = if opts.record.is_some() || opts.live.is_some() {
        let (rec, tap) = Recorder::tapped(
            |t| me.resolve(t),
            RecordOptions {
                path: opts.record.clone(),
                live: opts.live,
                world: Some(c.sim.world.clone()),
                cmd_vel_stamped: c.brain.node.cmd_vel_type == CmdVelType::TwistStamped,
                writer_init: Some(crate::affinity::off_the_pinned_cpu),
            },
        )?;
        (Some(rec), Some(tap))
    } else {
        (None, None)
    };
    let (sim, sim_handle) = SimulatorNode::new_tapped(
        &sim_ctx,
        ns,
        "simulator",
        place.remaps(),
        sim_p,
        tap.clone(),
    )?;
    let (brain, brain_handle) =
        BrainNode::new_tapped(&brain_ctx, ns, "brain", place.remaps(), brain_p, tap)?;
    if let Some(rec) = &recorder {
        rec.ready();
        for r in rec.refused() {
            tracing::debug!("recording: not recorded, a type it does not know: {r}");
        }
    }

    let (tx, mut rx) = mpsc::channel::<Msg>(65_536);
    let events =
        me.subscription::<EpisodeEvent>("episode", EpisodeEvent::type_name(), qos::events())?;
    let mut readers = Readers::new();
    readers.add(events, tx.clone(), |r| r.map_or_else(Msg::Bad, Msg::Event));
    let odom = me.subscription::<Odometry>("odom", Odometry::type_name(), qos::sensor_data())?;
    readers.add(odom, tx.clone(), |r: Result<Odometry, String>| match r {
        Ok(o) => Msg::Odom(stamp(&o.header), planar_pose(&o)),
        Err(e) => Msg::Bad(e),
    });
    let weights = me.subscription::<GroupWeights>(
        "brain/group_weights",
        GroupWeights::type_name(),
        qos::reliable(),
    )?;
    readers.add(weights, tx, |r| r.map_or_else(Msg::Bad, Msg::Weights));
    readers.spawn();
    let heard = Arc::new(Mutex::new(Heard::default()));
    let h = heard.clone();
    let every = u64::from(c.launcher.protocol.record.trajectory_every.max(1));
    let period_ns = (c.sim.control_period * 1e9).round() as u64;
    let listener = tokio::spawn(async move {
        while let Some(m) = rx.recv().await {
            let mut h = h.lock().expect("listener lock");
            match m {
                Msg::Event(e) => h.events.push(e),
                Msg::Odom(t, pose) => {
                    if (t / period_ns).is_multiple_of(every) {
                        h.odom.push((t, pose));
                    }
                }
                Msg::Weights(w) => {
                    let groups = w
                        .pre_groups
                        .iter()
                        .zip(&w.post_groups)
                        .zip(&w.mean_weight)
                        .map(|((a, b), m)| (a.clone(), b.clone(), *m))
                        .collect();
                    h.weights.push((stamp(&w.header), groups));
                }
                Msg::Bad(e) => tracing::warn!("launcher: undecodable message: {e}"),
            }
        }
        Ok(())
    });
    let sim_task = tokio::spawn(async move {
        sim.run().await.context("simulator node")?;
        Ok(())
    });
    let brain_task = tokio::spawn(async move {
        brain.run().await.context("brain node")?;
        Ok(())
    });
    if let Some(a) = recorder.as_ref().and_then(Recorder::live_addr) {
        tracing::info!("live view: ws://{a} (Foxglove: open connection, Foxglove WebSocket)");
    }
    Ok(Running {
        sim: sim_handle,
        brain: brain_handle,
        heard,
        tasks: vec![sim_task, brain_task, listener],
        trajectory_every: c.launcher.protocol.record.trajectory_every,
        period_ns,
        recorder,
        _launcher: me,
    })
}

/// Progress display of one phase.
struct Progress {
    bar: Option<ProgressBar>,
    started: Instant,
    sim_start_ns: u64,
}

impl Progress {
    fn new(quiet: bool, len: u64, what: &str, unit: &str) -> Self {
        let bar = (!quiet).then(|| {
            let b = ProgressBar::new(len);
            b.set_style(
                ProgressStyle::with_template(&format!(
                    "{what:>8} [{{bar:30}}] {{pos}}/{{len}} {unit}  {{msg}}"
                ))
                .expect("valid template")
                .progress_chars("=> "),
            );
            b
        });
        Self {
            bar,
            started: Instant::now(),
            sim_start_ns: 0,
        }
    }

    fn update(&self, pos: u64, ended: &[&EpisodeEvent], sim_ns: u64) {
        let Some(b) = &self.bar else { return };
        let done: Vec<_> = ended
            .iter()
            .filter(|e| e.event != EpisodeEvent::TRUNCATED)
            .collect();
        let reached = done
            .iter()
            .filter(|e| e.event == EpisodeEvent::REACHED)
            .count();
        let rtf = (sim_ns.saturating_sub(self.sim_start_ns)) as f64 * 1e-9
            / self.started.elapsed().as_secs_f64().max(1e-9);
        b.set_position(pos);
        b.set_message(format!(
            "episodes {}, reached {:.0} %, {:.0}x real time",
            done.len(),
            if done.is_empty() {
                0.0
            } else {
                100.0 * reached as f64 / done.len() as f64
            },
            rtf
        ));
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}

impl Running {
    /// The simulator's handle (its status: simulated time, episodes).
    pub fn simulator(&self) -> &SimulatorHandle {
        &self.sim
    }

    /// The brain node's handle (phase, state, snapshots).
    pub fn brain(&self) -> &BrainHandle {
        &self.brain
    }

    /// Runs one phase to its end: `budget_s` of training, or `episodes`
    /// testing episodes, each lasting at most `timeout_s` (`None`: the
    /// simulator's `world.episode.timeout`).
    pub async fn phase(
        &mut self,
        phase: Phase,
        source: ScenarioSource,
        budget_s: Option<f64>,
        timeout_s: Option<f64>,
        quiet: bool,
    ) -> anyhow::Result<()> {
        if !self.brain.set_phase(phase).await {
            bail!("the brain node stopped");
        }
        let sequences = self.sim.status().sequences;
        let label = phase.to_string();
        let (len, unit) = match (&source, budget_s) {
            (_, Some(b)) => (b.round() as u64, "s"),
            (
                ScenarioSource::Generated {
                    episodes: Some(n), ..
                },
                None,
            ) => (u64::from(*n), "episodes"),
            _ => (0, "episodes"),
        };
        let mut progress = Progress::new(quiet, len, &label, unit);
        progress.sim_start_ns = self.sim.status().time_ns;
        if !self.sim.send(Control::Begin {
            source,
            phase: label.clone(),
            budget_s,
            timeout_s,
        }) {
            bail!("the simulator node stopped");
        }
        let mut sim = self.sim.clone();
        let done = sim.wait_for(move |s| s.sequences > sequences && !s.active);
        tokio::pin!(done);
        let mut tick = tokio::time::interval(Duration::from_millis(200));
        loop {
            tokio::select! {
                ok = &mut done => {
                    if !ok {
                        bail!("the simulator node stopped during {label}");
                    }
                    break;
                }
                _ = tick.tick() => {
                    let st = self.sim.status();
                    let h = self.heard.lock().expect("listener lock");
                    let ended: Vec<&EpisodeEvent> =
                        h.events.iter().filter(|e| e.phase == label && e.is_end()).collect();
                    let pos = if budget_s.is_some() {
                        st.time_ns.saturating_sub(progress.sim_start_ns) / 1_000_000_000
                    } else {
                        ended.len() as u64
                    };
                    progress.update(pos, &ended, h.odom.last().map_or(st.time_ns, |o| o.0));
                }
            }
        }
        // Every ending event the simulator published must have arrived.
        let expected = self.sim.status().episodes_ended as usize;
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            let got = {
                let h = self.heard.lock().expect("listener lock");
                h.events
                    .iter()
                    .filter(|e| e.phase == label && e.is_end())
                    .count()
            };
            if got >= expected {
                break;
            }
            if Instant::now() > deadline {
                bail!("{label}: {got} of {expected} episode events arrived over DDS");
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        progress.update(len, &[], self.sim.status().time_ns);
        progress.finish();
        Ok(())
    }

    /// The phase's results as heard on the topics.
    pub fn results(&self, label: &str) -> PhaseResult {
        let h = self.heard.lock().expect("listener lock");
        let mut episodes: Vec<(u64, u64, EpisodeRecord)> = Vec::new();
        let mut open: Option<(u64, u32)> = None;
        let mut events: Vec<&EpisodeEvent> = h.events.iter().filter(|e| e.phase == label).collect();
        events.sort_by_key(|e| (stamp(&e.header), e.is_end()));
        let mut phase_start = None;
        for e in events {
            let t = stamp(&e.header);
            if e.event == EpisodeEvent::STARTED {
                phase_start.get_or_insert(t);
                open = Some((t, e.episode));
                continue;
            }
            let outcome = outcome_of_code(e.event);
            let start = open.take().map_or(t, |(s, _)| s);
            episodes.push((
                start,
                t,
                EpisodeRecord {
                    episode: e.episode,
                    scenario_seed: (e.scenario_seed != 0).then_some(e.scenario_seed),
                    outcome,
                    duration: e.duration,
                    path_length: e.path_length,
                    straight_line_distance: e.straight_line_distance,
                    trajectory: Vec::new(),
                },
            ));
        }
        let mut odom = h.odom.clone();
        odom.sort_by_key(|o| o.0);
        odom.dedup_by_key(|o| o.0);
        if self.trajectory_every > 0 {
            for (start, end, rec) in &mut episodes {
                let lo = odom.partition_point(|o| o.0 < *start);
                let hi = odom.partition_point(|o| o.0 < *end);
                rec.trajectory = odom[lo..hi].iter().map(|o| o.1).collect();
            }
        }
        let t0 = phase_start.unwrap_or(0);
        let end = episodes.last().map_or(t0, |e| e.1);
        let weights = h
            .weights
            .iter()
            .filter(|(t, _)| *t >= t0 && *t <= end)
            .map(|(t, g)| WeightSample {
                t: (t - t0) as f64 * 1e-9,
                groups: g.clone(),
            })
            .collect();
        PhaseResult {
            sim_seconds: (end.saturating_sub(t0) + self.period_ns) as f64 * 1e-9,
            episodes: episodes.into_iter().map(|e| e.2).collect(),
            weights,
            raster: None,
            first_reward: None,
            // Over DDS the brain node counts these (its summary's `held`
            // and `paused`), per run rather than per phase.
            held_periods: 0,
            stopped_periods: 0,
        }
    }

    /// The live view's address, when it is served.
    pub fn live_addr(&self) -> Option<SocketAddr> {
        self.recorder.as_ref().and_then(Recorder::live_addr)
    }

    /// Finishes the recording, if there is one: what is still arriving,
    /// then the file's summary and footer; the live view stops.
    pub async fn finish_recording(&mut self) -> anyhow::Result<Option<RecordSummary>> {
        let Some(rec) = self.recorder.take() else {
            return Ok(None);
        };
        // The writer drains for a moment; the readers run on this runtime.
        let summary = tokio::task::spawn_blocking(move || rec.finish())
            .await
            .context("the recording's writer")??;
        Ok(Some(summary))
    }

    /// Stops the nodes and waits for them.
    pub async fn stop(self) -> anyhow::Result<()> {
        self.brain.shutdown();
        self.sim.send(Control::Shutdown);
        let mut tasks = self.tasks;
        // The listener ends when its readers do; do not wait for it.
        let listener = tasks.pop();
        for t in tasks {
            t.await.context("node task")??;
        }
        if let Some(l) = listener {
            l.abort();
        }
        Ok(())
    }
}

/// The runtime the nodes' tasks run on in lockstep: one thread. The tasks
/// take turns anyway (each period waits for the other node), and a
/// multi-threaded runtime only adds wake-ups between its workers (the
/// README's benchmark table has the measured difference).
pub fn lockstep_runtime() -> std::io::Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
}

/// [`run_dds`] as the main job runs it: on [`lockstep_runtime`], and, when
/// `launcher.dds.single_core` is on, with every thread it creates on one
/// CPU ([`crate::affinity`]); the calling thread gets its CPUs back
/// afterwards.
pub fn run_dds_blocking(
    c: &Configs,
    place: &Placement,
    quiet: bool,
) -> anyhow::Result<ExperimentResult> {
    Ok(run_dds_blocking_with(c, place, quiet, &RunOptions::default())?.0)
}

/// [`run_dds_blocking`], also returning the brain node's network at the
/// end (trained, then tested frozen): what `snn-nav run` deploys.
pub fn run_dds_trained_blocking(
    c: &Configs,
    place: &Placement,
    quiet: bool,
) -> anyhow::Result<(ExperimentResult, Network)> {
    run_dds_blocking_with(c, place, quiet, &RunOptions::default())
}

/// [`run_dds_trained_blocking`] with the extras of `opts` (a recording, the
/// live view).
pub fn run_dds_blocking_with(
    c: &Configs,
    place: &Placement,
    quiet: bool,
    opts: &RunOptions,
) -> anyhow::Result<(ExperimentResult, Network)> {
    let _pinned = pin_as_configured(c)?;
    let rt = lockstep_runtime().context("starting the async runtime")?;
    rt.block_on(run_dds_with(c, place, quiet, opts))
}

/// Pins the calling thread, and the threads it creates from now on, to one
/// CPU when `launcher.dds.single_core` is on ([`crate::affinity`]); the
/// guard restores the caller's CPUs.
pub fn pin_as_configured(c: &Configs) -> anyhow::Result<Option<crate::affinity::Pinned>> {
    if !c.launcher.dds.single_core {
        return Ok(None);
    }
    let p = crate::affinity::pin_to_one_cpu().context("pinning the experiment to one CPU")?;
    Ok(Some(p))
}

/// The whole experiment over DDS.
pub async fn run_dds(
    c: &Configs,
    place: &Placement,
    quiet: bool,
) -> anyhow::Result<ExperimentResult> {
    Ok(run_dds_with(c, place, quiet, &RunOptions::default())
        .await?
        .0)
}

/// [`run_dds`], also returning the brain node's network at the end.
pub async fn run_dds_trained(
    c: &Configs,
    place: &Placement,
    quiet: bool,
) -> anyhow::Result<(ExperimentResult, Network)> {
    run_dds_with(c, place, quiet, &RunOptions::default()).await
}

/// [`run_dds_trained`] with the extras of `opts` (a recording, the live
/// view).
pub async fn run_dds_with(
    c: &Configs,
    place: &Placement,
    quiet: bool,
    opts: &RunOptions,
) -> anyhow::Result<(ExperimentResult, Network)> {
    let p = &c.launcher.protocol;
    let mut r = start_with(c, place, opts).await?;
    r.phase(
        Phase::Train,
        ScenarioSource::Generated {
            seed: p.train.scenario_seed,
            episodes: None,
        },
        Some(p.train.sim_seconds),
        None,
        quiet,
    )
    .await?;
    let mut train = r.results("train");
    r.phase(
        Phase::Test,
        ScenarioSource::Generated {
            seed: p.test.scenario_seed,
            episodes: Some(p.test.episodes),
        },
        None,
        Some(p.test.timeout_in(c.sim.world.episode.timeout)),
        quiet,
    )
    .await?;
    let mut test = r.results("test");
    if let Some(mut records) = r.brain.take_records().await {
        let take = |phase| {
            records
                .rasters
                .iter()
                .rev()
                .find(|(p, _)| *p == phase)
                .map(|(_, r)| r.clone())
        };
        train.raster = take(Phase::Train);
        test.raster = take(Phase::Test);
        train.first_reward = records.first_reward.take();
    }
    let Some(net) = r.brain.snapshot().await else {
        bail!("the brain node stopped before its network could be read");
    };
    r.finish_recording().await?;
    r.stop().await?;
    Ok((
        ExperimentResult {
            controller: "snn".into(),
            train,
            test,
        },
        net,
    ))
}

/// The domain: `--domain`, else `ROS_DOMAIN_ID`, else [`DEFAULT_DOMAIN`].
pub fn domain(arg: Option<u16>) -> anyhow::Result<u16> {
    match arg {
        Some(d) => Ok(dds::parse_domain_id(&d.to_string())?),
        None if std::env::var_os("ROS_DOMAIN_ID").is_some() => Ok(dds::domain_id_from_env()?),
        None => Ok(DEFAULT_DOMAIN),
    }
}
