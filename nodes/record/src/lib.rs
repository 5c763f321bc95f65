//! Recordings of the snn-nav nodes in MCAP (ROS 2 message encoding), so
//! that `ros2 bag info` / `ros2 bag play` and Foxglove open them, and the
//! same messages live to Foxglove over its WebSocket protocol:
//!
//! * [`schema`]: `ros2msg` schemas from the project's `.msg` files;
//! * [`file`]: the MCAP file (one channel per topic, CDR payloads,
//!   uncompressed chunks flushed as they fill);
//! * [`recorder`]: every topic of the simulator and brain nodes, tapped
//!   from their publishers in the same process or read over DDS, plus the
//!   view's topics from
//!   [`scene`] (the pose as `/tf`, the arena and path as markers);
//! * [`node_record`]: a node recording what it publishes (its `record`
//!   parameter);
//! * [`live`]: the live view, a Foxglove WebSocket server streaming the
//!   same channels while the run trains;
//! * [`replay`]: a recording read back into the experiment's results, for
//!   the figures.

pub mod file;
pub mod live;
pub mod node_record;
pub mod recorder;
pub mod replay;
pub mod scene;
pub mod schema;

pub use file::{McapFile, RecordError};
pub use node_record::NodeRecording;
pub use recorder::{Out, RecordOptions, RecordSummary, Recorder};
pub use replay::{ReplayError, Replayed, replay};
