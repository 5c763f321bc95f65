//! The brain node: runs the spiking network on the robot's sensor topics
//! and drives the wheels.
//!
//! A thin adapter over the pure `snn-nav-brain` library; see [`node`] for
//! the topic table and [`params`] for the parameters (`config/brain.yaml`).

pub mod node;
pub mod params;
pub mod process;

pub use node::{BrainControl, BrainHandle, BrainNode, BrainNodeError, BrainSummary};
pub use params::{BrainParams, BrainTimeMode};
