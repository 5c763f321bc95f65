//! The launcher's parameters (`config/experiment.yaml`) and [`Configs`],
//! every node's parameters for one experiment: `snn-nav run` over DDS,
//! `snn-nav experiment` and `snn-nav sweep` in-process.

use serde::Deserialize;
use snn_nav_experiment::baselines::BaselinesConfig;
use snn_nav_experiment::{Protocol, Setup};

use crate::brain::BrainParams;
use crate::decl::Declaration;
use crate::error::{ConfigError, non_negative};
use crate::file::{ParamFile, Params};
use crate::load::{self, NodeParams};
use crate::reward::RewardParams;
use crate::shipped;
use crate::simulator::SimulatorParams;

/// The launcher's own parameters.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LauncherParams {
    /// The robot profile (`config/robots/NAME.yaml`) laid under the
    /// user's parameters (see [`crate::robot`]).
    pub robot: String,
    /// The experiment protocol.
    pub protocol: Protocol,
    /// Seed of the brain.
    pub seed: u64,
    /// Obstacles per scenario (overrides `world.obstacles.count`).
    pub obstacles: u32,
    /// The baselines.
    pub baselines: BaselinesConfig,
    /// Training checkpoints of `snn-nav experiment`.
    pub checkpoint: ExperimentCheckpointParams,
    /// How `snn-nav run` runs the nodes over DDS.
    pub dds: DdsRunParams,
}

/// How `snn-nav run` runs the two nodes over DDS (`launcher.dds`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DdsRunParams {
    /// Run every thread of the lockstep experiment on one CPU: the chain
    /// of hand-offs is serial, and cross-core wake-ups cost more than they
    /// give.
    pub single_core: bool,
}

/// When `snn-nav experiment --checkpoint-dir` writes training checkpoints
/// (`launcher.checkpoint`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentCheckpointParams {
    /// Training episodes between checkpoints (0: off).
    pub every_episodes: u32,
    /// Simulated training seconds between checkpoints (0: off).
    pub every_sim_seconds: f64,
    /// Newest checkpoints kept (at least 2).
    pub keep: usize,
}

impl NodeParams for LauncherParams {
    const NODE: &'static str = "launcher";
    const SHIPPED: &'static str = shipped::EXPERIMENT;
    const SHIPPED_PATH: &'static str = "config/experiment.yaml";

    fn from_params(p: &Params) -> Result<Self, ConfigError> {
        Ok(p.deserialize()?)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        crate::robot::check(&self.robot)?;
        self.protocol
            .validate()
            .map_err(|e| ConfigError::library("protocol", e))?;
        self.baselines
            .qlearning
            .validate()
            .map_err(|e| ConfigError::library("baselines.qlearning", e))?;
        non_negative(
            "checkpoint.every_sim_seconds",
            self.checkpoint.every_sim_seconds,
        )
    }

    fn declarations() -> &'static [Declaration] {
        crate::decl::launcher::DECLARATIONS
    }
}

/// All parameters of one experiment: the simulator's, the brain's, the
/// reward node's and the launcher's.
#[derive(Debug, Clone)]
pub struct Configs {
    /// The simulator node's.
    pub sim: SimulatorParams,
    /// The brain node's.
    pub brain: BrainParams,
    /// The reward node's (its rule teaches with `protocol.train.teacher:
    /// sensors`).
    pub reward: RewardParams,
    /// The launcher's.
    pub launcher: LauncherParams,
}

/// The nodes whose parameters an experiment takes, in the order of
/// `NODE:NAME:=VALUE` overrides.
pub const NODES: [&str; 4] = ["simulator", "brain", "reward", "launcher"];

/// Splits `NODE:NAME:=VALUE` overrides by node. `robot:=NAME` without a
/// node selects the robot profile of all of them: an experiment has one
/// robot.
fn split_overrides(overrides: &[String]) -> Result<[Vec<String>; 4], ConfigError> {
    let mut out: [Vec<String>; 4] = Default::default();
    for o in overrides {
        if o.split_once(":=")
            .is_some_and(|(n, _)| n.trim() == crate::robot::PARAM)
        {
            for node in &mut out {
                node.push(o.clone());
            }
            continue;
        }
        let bad = |message: String| ConfigError::invalid(o.clone(), message);
        let Some((node, rest)) = o.split_once(':').filter(|(_, r)| r.contains(":=")) else {
            return Err(bad(format!(
                "expected NODE:NAME:=VALUE with NODE one of {} (or robot:=NAME)",
                NODES.join(", ")
            )));
        };
        let Some(i) = NODES.iter().position(|n| *n == node) else {
            return Err(bad(format!(
                "unknown node {node:?} (one of {})",
                NODES.join(", ")
            )));
        };
        out[i].push(rest.to_owned());
    }
    Ok(out)
}

/// Node `node`'s parameters: shipped defaults, the sections of `files` for
/// it, then its `overrides`; checked.
fn node_section<N: NodeParams>(
    files: &[ParamFile],
    node: &str,
    overrides: &[String],
) -> Result<N, ConfigError> {
    let own: Vec<ParamFile> = files
        .iter()
        .filter(|f| f.has_node("/", node))
        .cloned()
        .collect();
    load::typed(&load::tree::<N>("/", node, &own, overrides)?)
}

impl Configs {
    /// Shipped defaults, then the robot profile (`robot:=NAME`, see
    /// [`crate::robot`]), then `files` (each holds sections for any of the
    /// four nodes, and at least one), then `NODE:NAME:=VALUE` overrides.
    pub fn load(files: &[String], overrides: &[String]) -> Result<Self, ConfigError> {
        Self::from_files(&load::read_files(files)?, overrides)
    }

    /// [`Self::load`] with the parameter files already parsed (from text
    /// kept elsewhere, as a sweep's study definition keeps it).
    pub fn from_files(files: &[ParamFile], overrides: &[String]) -> Result<Self, ConfigError> {
        let [sim_o, brain_o, reward_o, launcher_o] = split_overrides(overrides)?;
        if let Some(f) = files
            .iter()
            .find(|f| !NODES.iter().any(|n| f.has_node("/", n)))
        {
            return Err(ConfigError::invalid(
                f.source_name(),
                format!(
                    "holds no section for any of {} (expected a key such as `brain:` holding `ros__parameters:`)",
                    NODES.join(", ")
                ),
            ));
        }
        let sim: SimulatorParams = node_section(files, "simulator", &sim_o)?;
        let brain: BrainParams = node_section(files, "brain", &brain_o)?;
        let reward: RewardParams = node_section(files, "reward", &reward_o)?;
        let launcher: LauncherParams = node_section(files, "launcher", &launcher_o)?;
        let mut c = Self {
            sim,
            brain,
            reward,
            launcher,
        };
        c.sim.world.obstacles.count = c.launcher.obstacles;
        c.sim
            .world
            .validate()
            .map_err(|e| ConfigError::library("world (with launcher.obstacles)", e))?;
        c.check_same_robot()?;
        c.check_robot_limits()?;
        Ok(c)
    }

    /// The four nodes must have selected the same robot profile: a brain
    /// scaled for one robot driving another is a mistake, and its numbers
    /// alone would not say which.
    fn check_same_robot(&self) -> Result<(), ConfigError> {
        let l = &self.launcher.robot;
        for (node, r) in [
            ("simulator", &self.sim.robot),
            ("brain", &self.brain.node.robot),
            ("reward", &self.reward.robot),
        ] {
            if r != l {
                return Err(ConfigError::invalid(
                    format!("{node}:robot"),
                    format!(
                        "{r:?} differs from launcher:robot ({l:?}); select the robot of all nodes with -p robot:=NAME"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The robot profile the experiment runs.
    pub fn robot(&self) -> &str {
        &self.launcher.robot
    }

    /// The brain's idea of the robot (`decoding.limits`) must be the
    /// simulated robot: otherwise it commands what the wheels cannot do
    /// (and the simulator clamps), or less than they can.
    fn check_robot_limits(&self) -> Result<(), ConfigError> {
        let l = &self.brain.brain.decoding.limits;
        let r = &self.sim.world.robot;
        for (name, brain, sim) in [
            ("wheel_radius", l.wheel_radius, r.wheel_radius),
            ("axle_length", l.axle_length, r.axle_length),
            ("max_wheel_speed", l.max_wheel_speed, r.max_wheel_speed),
        ] {
            if brain != sim {
                return Err(ConfigError::invalid(
                    format!("brain:decoding.limits.{name}"),
                    format!(
                        "{brain} differs from the simulated robot's world.robot.{name} ({sim}); \
                         set both to the robot's value"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The in-process experiment's setup.
    pub fn setup(&self) -> Setup {
        Setup {
            world: self.sim.world.clone(),
            reward: self.sim.reward.clone(),
            sensor_rule: Some(self.reward.rule.clone()),
            session: self.sim.session(),
            protocol: self.launcher.protocol.clone(),
        }
    }
}
