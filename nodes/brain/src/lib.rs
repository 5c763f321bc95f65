//! The brain node: runs the spiking network on the robot's sensor topics
//! and drives the wheels.
//!
//! A thin adapter over the pure `snn-nav-brain` library: [`node`] has the
//! topic table and the node itself, [`lockstep`] and [`realtime`] how it
//! paces itself, [`state`] its state files. Its parameters
//! (`config/brain.yaml`) are `snn_nav_config::BrainParams`.

pub mod lockstep;
pub mod node;
pub mod process;
pub mod realtime;
pub mod state;

pub use node::{BrainControl, BrainHandle, BrainNode, BrainNodeError, BrainSummary};
