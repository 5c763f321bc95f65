//! The launcher: brings the simulator and brain nodes up in one process
//! over DDS and runs the paper's experiment ([`dds`]), loads every node's
//! parameters ([`configs`]), and writes the results ([`report`]).

pub mod affinity;
pub mod configs;
pub mod dds;
pub mod report;

pub use configs::{Configs, DdsRunParams, LauncherParams};
