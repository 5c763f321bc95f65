//! The scan_to_range node: a stock TurtleBot3 has a planar laser scanner,
//! not the ultrasonic pair the brain reads. This node turns two sectors of
//! its scan into the two `Range` topics, so that such a robot can run the
//! brain and the reward node unchanged.
//!
//! | topic (relative, remappable) | type | QoS | |
//! |---|---|---|---|
//! | `scan` | `sensor_msgs/msg/LaserScan` | `scan_qos` (best effort by default) | subscribed |
//! | `ultrasonic/left`, `ultrasonic/right` | `sensor_msgs/msg/Range` (Jazzy layout) | sensor data (best effort) | published |
//!
//! Each sector (`left`, `right`: centre angle and width, REP-103 angles)
//! reads the nearest valid return of its rays, with REP-117's `±inf`; see
//! [`sectors`] for the exact rule. Parameters in
//! `config/scan_to_range.yaml`.

pub mod node;
pub mod process;
pub mod sectors;

pub use node::{ScanNode, ScanNodeError, ScanSummary};
