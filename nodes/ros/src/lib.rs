//! Shared ROS 2 plumbing for the snn-nav nodes.
//!
//! - [`dds`]: DDS participants limited to loopback by default (SPEC section
//!   7), with an explicit option to widen for a multi-host robot, and
//!   `ROS_DOMAIN_ID`.
//! - [`args`]: `--ros-args` parsing (`-r`, `-p`, `--params-file`, `__ns`,
//!   `__node`), as `ros2 run` passes them.
//! - [`names`]: ROS 2 name resolution (relative, absolute, `~` private
//!   names) and remapping.
//! - [`qos`]: the QoS profiles of the interface contract.
//! - [`node`]: a node handle that creates publishers and subscriptions by
//!   their ROS names, resolved and remapped.
//! - [`security`]: DDS Security with SROS2 enclaves (`ROS_SECURITY_*`),
//!   still limited to the participant's scope.
//! - [`params`]: the six ROS 2 parameter services and `/parameter_events`,
//!   from a node's declaration list; [`clock`]: `/clock` for `use_sim_time`.
//! - [`logging`]: the console as rcl's (`[INFO] [sec.nsec] [node]: ...`),
//!   `--log-level`, and [`rosout`]: the node's records on `/rosout`.
//! - [`tap`]: a copy of what a node publishes, for a recording in the same
//!   process.

pub mod args;
pub mod clock;
pub mod dds;
pub mod logging;
pub mod names;
pub mod node;
pub mod params;
pub mod process;
pub mod publish;
pub mod qos;
pub mod reader;
pub mod rosout;
pub mod security;
pub mod signals;
pub mod tap;
pub mod throttle;

pub use args::RosArgs;
pub use dds::{DdsScope, domain_id_from_env};
pub use node::RosNode;
pub use publish::{Pub, PublishError, PublishExt};
pub use tap::{Tap, TapSink};
pub use throttle::WarnThrottle;
