//! `rcl_interfaces`: the log records of `/rosout`.

use serde::{Deserialize, Serialize};

use crate::{builtin_interfaces::Time, ros_message};

/// `rcl_interfaces/msg/Log`: one log record of a node, as rcl publishes it
/// on `/rosout` (`ros2 topic echo /rosout`).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Eq, Default)]
pub struct Log {
    /// When the record was made (wall clock).
    pub stamp: Time,
    /// Severity: [`Log::DEBUG`], [`Log::INFO`], [`Log::WARN`],
    /// [`Log::ERROR`] or [`Log::FATAL`].
    pub level: u8,
    /// The logger's name: the node's (`brain`, or `robot1.brain` in
    /// namespace `/robot1`).
    pub name: String,
    /// The whole message.
    pub msg: String,
    /// Source file of the record.
    pub file: String,
    /// Function (or module path) of the record.
    pub function: String,
    /// Line in `file`.
    pub line: u32,
}
ros_message!(Log, "rcl_interfaces", "Log", {
    DEBUG: byte = 10,
    INFO: byte = 20,
    WARN: byte = 30,
    ERROR: byte = 40,
    FATAL: byte = 50,
});
