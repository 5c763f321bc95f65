//! The configuration floor of snn-nav: every node's parameters, from ROS 2
//! parameter files and `--ros-args` overrides, with errors that name the
//! culprit. Pure: no DDS, no threads; the nodes, the launcher and the
//! in-process commands all load their parameters through it.
//!
//! | module | holds |
//! |---|---|
//! | [`file`] | the ROS 2 parameter-file format: node sections, wildcards, dotted keys, `name:=value` overrides, typed deserialisation |
//! | [`load`] | the one layered loader: shipped defaults, then files, then overrides ([`NodeParams`]) |
//! | [`shipped`] | the shipped `config/*.yaml`, `config/robots/*.yaml` and `config/noise/*.yaml`, compiled in |
//! | [`robot`] | robot profiles: the `robot` parameter and where its file is layered |
//! | [`noise`] | sensor noise presets: the simulator's `noise_preset` parameter, layered over the profile |
//! | [`decl`] | parameter declarations: name, type, unit, description, range, dynamic |
//! | [`live`] | a running node's parameters: typed leaves, and the rules for changing them |
//! | [`brain`], [`simulator`], [`reward`], [`launcher`] | each node's parameter types, embedding the pure libraries' configs |
//!
//! Library configs are embedded, not mirrored: the brain node's parameters
//! hold a [`snn_nav_brain::BrainConfig`], the simulator's a
//! [`snn_nav_world::WorldConfig`], as the tables of the same names in the
//! files.

pub mod brain;
pub mod decl;
pub mod error;
pub mod file;
pub mod launcher;
pub mod live;
pub mod load;
pub mod noise;
mod overlay;
pub mod qos;
pub mod reward;
pub mod robot;
pub mod scan;
pub mod shipped;
pub mod simulator;

pub use brain::{BrainNodeParams, BrainParams, BrainTimeMode, CheckpointParams};
pub use error::ConfigError;
pub use file::{ParamError, ParamFile, Params, ROS_PARAMETERS};
pub use launcher::{Configs, DdsRunParams, ExperimentCheckpointParams, LauncherParams};
pub use live::LiveParams;
pub use load::{NodeParams, load};
pub use qos::{Reliability, SensorQos};
pub use reward::{RewardParams, RewardTimeMode};
pub use scan::{RadiationType, ScanParams, Sector};
pub use simulator::{CmdVelType, EpisodeParams, Frames, RangeLayout, SimulatorParams, TimeMode};
