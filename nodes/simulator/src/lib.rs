//! The simulator node: publishes the world's sensors, odometry, clock,
//! episodes and reward over ROS 2, and takes wheel commands.
//!
//! A thin adapter: the world and the episode sequence are the pure
//! `snn-nav-world` and `snn-nav-session` crates; this crate only turns
//! frames into topics and topics into commands. See [`node`] for the topic
//! table; its parameters (`config/simulator.yaml`) are
//! `snn_nav_config::SimulatorParams`.

pub mod node;
pub mod process;

pub use node::{
    Control, SimulatorError, SimulatorHandle, SimulatorNode, SimulatorStatus, SimulatorSummary,
};
