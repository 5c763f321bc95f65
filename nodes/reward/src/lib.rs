//! The reward node: derives reward and punishment from the robot's own
//! sensors (colour intensity and ultrasonic range), as a real robot must,
//! and publishes it on `reward` for the brain.
//!
//! | topic (relative, remappable) | type | QoS | |
//! |---|---|---|---|
//! | `ultrasonic/left`, `ultrasonic/right` | `sensor_msgs/msg/Range` | sensor data | subscribed |
//! | `colour/left`, `colour/right` | `snn_nav_msgs/msg/ColourReading` | sensor data | subscribed |
//! | `reward` | `snn_nav_msgs/msg/Reward` | reliable | published |
//!
//! The rule is `snn_nav_reward::SensorJudge`; parameters in
//! `config/reward.yaml`.

pub mod node;
pub mod process;

pub use node::{RewardNode, RewardNodeError};
