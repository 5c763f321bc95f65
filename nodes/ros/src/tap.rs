//! A copy of every message a node publishes, serialized as it is
//! published: how a recording sees the nodes of its own process without a
//! DDS reader of its own (each extra reader makes DDS deliver every sample
//! once more, which is what slowed a recorded lockstep run).

use std::sync::Arc;

/// Where tapped messages go (a recording).
pub trait TapSink: Send + Sync {
    /// The sink's channel for messages of Rust type `rust_type`
    /// (`std::any::type_name`) on `topic` (fully resolved), or `None` when
    /// the sink does not take them: that publisher is not tapped.
    fn channel(&self, topic: &str, rust_type: &'static str) -> Option<u32>;

    /// One message on `channel`: its CDR serialization, encapsulation
    /// header first (as on the wire). Must not block.
    fn message(&self, channel: u32, cdr: Vec<u8>);
}

/// A shared sink, handed to a node before it creates its publishers.
pub type Tap = Arc<dyn TapSink>;
