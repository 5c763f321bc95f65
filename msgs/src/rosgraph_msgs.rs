//! `rosgraph_msgs`: the simulation clock.

use serde::{Deserialize, Serialize};

use crate::{builtin_interfaces::Time, ros_message};

/// `rosgraph_msgs/msg/Clock`: the current simulation time, published on
/// `/clock` for nodes with `use_sim_time`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Clock {
    /// Current sim time.
    pub clock: Time,
}
ros_message!(Clock, "rosgraph_msgs", "Clock");
