//! Loading every node's parameters for the launcher commands: the shipped
//! files in `config/`, then user files, then `NODE:NAME:=VALUE` overrides.

use anyhow::{Context, bail};
use serde::Deserialize;
use snn_nav_brain_node::BrainParams;
use snn_nav_experiment::baselines::BaselinesConfig;
use snn_nav_experiment::{Protocol, Setup};
use snn_nav_params::{ParamFile, shipped};
use snn_nav_simulator_node::SimulatorParams;

/// The launcher's own parameters (`config/experiment.yaml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LauncherParams {
    /// The experiment protocol.
    pub protocol: Protocol,
    /// Seed of the brain.
    pub seed: u64,
    /// Obstacles per scenario (overrides `world.obstacles.count`).
    pub obstacles: u32,
    /// The baselines.
    pub baselines: BaselinesConfig,
    /// Training checkpoints of `snn-nav experiment`.
    pub checkpoint: CheckpointParams,
    /// How `snn-nav run` runs the nodes over DDS.
    pub dds: DdsRunParams,
}

/// How `snn-nav run` runs the two nodes over DDS (`launcher.dds` in
/// `config/experiment.yaml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DdsRunParams {
    /// Run every thread of the lockstep experiment on one CPU (see
    /// [`crate::affinity`]).
    pub single_core: bool,
}

/// When `snn-nav experiment --checkpoint-dir` writes training checkpoints
/// (`launcher.checkpoint` in `config/experiment.yaml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointParams {
    /// Training episodes between checkpoints (0: off).
    pub every_episodes: u32,
    /// Simulated training seconds between checkpoints (0: off).
    pub every_sim_seconds: f64,
    /// Newest checkpoints kept (at least 2).
    pub keep: usize,
}

/// All parameters of one experiment.
#[derive(Debug, Clone)]
pub struct Configs {
    /// The simulator node's.
    pub sim: SimulatorParams,
    /// The brain node's.
    pub brain: BrainParams,
    /// The launcher's.
    pub launcher: LauncherParams,
}

/// Splits `NODE:NAME:=VALUE` overrides by node.
fn split_overrides(overrides: &[String]) -> anyhow::Result<[Vec<String>; 3]> {
    let mut out: [Vec<String>; 3] = Default::default();
    for o in overrides {
        let Some((node, rest)) = o.split_once(':').filter(|(_, r)| r.contains(":=")) else {
            bail!(
                "override {o:?}: expected NODE:NAME:=VALUE with NODE one of simulator, brain, launcher"
            );
        };
        let i = match node {
            "simulator" => 0,
            "brain" => 1,
            "launcher" => 2,
            other => bail!("override {o:?}: unknown node {other:?} (simulator, brain or launcher)"),
        };
        out[i].push(rest.to_owned());
    }
    Ok(out)
}

impl Configs {
    /// Shipped defaults, then `files` (each may hold any of the three
    /// nodes' sections), then overrides.
    pub fn load(files: &[String], overrides: &[String]) -> anyhow::Result<Self> {
        let [sim_o, brain_o, launcher_o] = split_overrides(overrides)?;
        let with = |node: &str| -> anyhow::Result<Vec<String>> {
            let mut v = Vec::new();
            for f in files {
                let file = ParamFile::read(std::path::Path::new(f))?;
                if file.node_params("/", node).is_ok() {
                    v.push(f.clone());
                }
            }
            Ok(v)
        };
        let sim = SimulatorParams::load("/", "simulator", &with("simulator")?, &sim_o)?;
        let brain = BrainParams::load("/", "brain", &with("brain")?, &brain_o)?;
        let mut params = ParamFile::parse(shipped::EXPERIMENT, "config/experiment.yaml")?
            .node_params("/", "launcher")?;
        for f in with("launcher")? {
            params.merge(ParamFile::read(std::path::Path::new(&f))?.node_params("/", "launcher")?);
        }
        for o in &launcher_o {
            params.apply_override(o)?;
        }
        let launcher: LauncherParams = params.deserialize().context("launcher parameters")?;
        launcher.protocol.validate()?;
        launcher.baselines.qlearning.validate()?;
        let every = launcher.checkpoint.every_sim_seconds;
        if !(every.is_finite() && every >= 0.0) {
            bail!("launcher: checkpoint.every_sim_seconds must be finite and >= 0, got {every}");
        }
        let mut c = Self {
            sim,
            brain,
            launcher,
        };
        c.sim.world.obstacles.count = c.launcher.obstacles;
        c.sim
            .world
            .validate()
            .context("world with the launcher's obstacle count")?;
        Ok(c)
    }

    /// The in-process experiment's setup.
    pub fn setup(&self) -> Setup {
        Setup {
            world: self.sim.world.clone(),
            reward: self.sim.reward.clone(),
            session: self.sim.session(),
            protocol: self.launcher.protocol.clone(),
        }
    }
}
