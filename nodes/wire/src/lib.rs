//! The wire layer: every conversion between the ROS 2 messages of the
//! interface contract (`snn-nav-msgs`) and the pure libraries' types, in
//! one place, so that the simulator, brain and reward nodes and the
//! launcher read and write the topics the same way.
//!
//! | module | between |
//! |---|---|
//! | [`time`] | simulated nanoseconds and `builtin_interfaces/Time`, headers |
//! | [`sensors`] | world readings and `sensor_msgs/Range`, `snn_nav_msgs/ColourReading`; checked readings for the brain and the reward node |
//! | [`commands`] | `geometry_msgs/Twist`, `TwistStamped`, `std_msgs/Float64MultiArray` and wheel commands |
//! | [`reward`] | reward verdicts and `snn_nav_msgs/Reward` |
//! | [`episode`] | session events, outcomes and `snn_nav_msgs/EpisodeEvent` |
//! | [`odometry`] | frames (poses) and `nav_msgs/Odometry`, `rosgraph_msgs/Clock` |
//! | [`inputs`] | the four sensor subscriptions as checked readings |
//! | [`assemble`] | frames put back together from their per-topic parts |
//!
//! Only [`inputs`] touches DDS (it subscribes a node to the sensor topics);
//! the rest converts messages.

pub mod assemble;
pub mod commands;
pub mod episode;
pub mod inputs;
pub mod odometry;
pub mod reward;
pub mod sensors;
pub mod time;

pub use assemble::FrameAssembler;
