//! The launcher: brings the simulator and brain nodes up in one process
//! over DDS and runs the paper's experiment ([`dds`]).

pub mod affinity;
pub mod dds;
pub mod secure;
