//! The parameter files shipped in `config/`, compiled in so that every
//! binary and test has the same defaults as the files a user edits (an
//! installed binary needs no source tree).

/// `config/simulator.yaml`.
pub const SIMULATOR: &str = include_str!("../../../config/simulator.yaml");
/// `config/brain.yaml`.
pub const BRAIN: &str = include_str!("../../../config/brain.yaml");
/// `config/reward.yaml`.
pub const REWARD: &str = include_str!("../../../config/reward.yaml");
/// `config/scan_to_range.yaml`.
pub const SCAN_TO_RANGE: &str = include_str!("../../../config/scan_to_range.yaml");
/// `config/experiment.yaml`.
pub const EXPERIMENT: &str = include_str!("../../../config/experiment.yaml");
