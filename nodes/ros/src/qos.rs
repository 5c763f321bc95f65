//! QoS profiles of the interface contract (SPEC section 4), compatible with
//! rclpy's and rclcpp's defaults.
//!
//! | profile | used for | reliability | durability | history |
//! |---|---|---|---|---|
//! | [`sensor_data`] | ultrasonic, colour, odometry | best effort | volatile | keep last 5 (rclcpp `SensorDataQoS`) |
//! | [`reliable`] | commands, reward, brain outputs | reliable | volatile | keep last 100 |
//! | [`events`] | episode events | reliable | transient local | keep last 100 |
//! | [`clock`] | `/clock` | best effort | volatile | keep last 1 (rclcpp `ClockQoS`) |
//!
//! A reliable reader never matches a best-effort writer, so every reader of
//! sensor data is best effort (it matches both kinds of writer). Depths are
//! keep-last rather than keep-all: rustdds' receive cache ignores keep-all
//! and holds 64 samples.

use std::time::Duration;

use ros2_client::QosProfile;
use ros2_client::qos::{Durability, History, WhenFull};

/// Best effort, volatile, keep last 5.
pub fn sensor_data() -> QosProfile {
    QosProfile::subscription_default().history(History::KeepLast { depth: 5 })
}

/// Sensor data with a chosen reliability and depth, volatile (a robot
/// driver's publishers come in both reliabilities and depths 1 to 10).
pub fn sensor_data_with(reliable: bool, depth: usize) -> QosProfile {
    let q = QosProfile::subscription_default().history(History::KeepLast { depth });
    if reliable {
        q.reliability_reliable(WhenFull::Wait(Duration::from_secs(1)))
    } else {
        q
    }
}

/// Reliable, volatile, keep last 100; a full send window waits up to 1 s.
pub fn reliable() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(Duration::from_secs(1)))
        .history(History::KeepLast { depth: 100 })
}

/// Reliable, transient local (late joiners get the last 100), keep last 100.
pub fn events() -> QosProfile {
    reliable().durability(Durability::TransientLocal)
}

/// Best effort, volatile, keep last 1.
pub fn clock() -> QosProfile {
    QosProfile::subscription_default()
}
