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

/// The sensor noise presets of `config/noise/`, by name (the value of the
/// simulator's `noise_preset` parameter), the default first; see
/// [`crate::noise`].
pub const NOISE_PRESETS: [(&str, &str); 3] = [
    ("none", include_str!("../../../config/noise/none.yaml")),
    ("hcsr04", include_str!("../../../config/noise/hcsr04.yaml")),
    ("harsh", include_str!("../../../config/noise/harsh.yaml")),
];

/// The robot profiles of `config/robots/`, by name (the value of the
/// `robot` parameter), the default first. Compiled in so that a node run
/// from any directory finds them; see [`crate::robot`].
pub const ROBOTS: [(&str, &str); 3] = [
    (
        "turtlebot3_burger",
        include_str!("../../../config/robots/turtlebot3_burger.yaml"),
    ),
    ("epuck2", include_str!("../../../config/robots/epuck2.yaml")),
    (
        "rosbot2",
        include_str!("../../../config/robots/rosbot2.yaml"),
    ),
];
