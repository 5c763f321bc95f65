//! Publishing with an error that names the topic.

use ros2_client::Publisher;
use serde::Serialize;

/// A publish failed.
#[derive(Debug, thiserror::Error)]
#[error("publishing on {topic}: {message}")]
pub struct PublishError {
    /// The topic (as the node names it).
    pub topic: &'static str,
    /// rustdds' message.
    pub message: String,
}

/// `publish` with the topic named in the error.
pub trait PublishExt<M> {
    /// Publishes `m`, naming `topic` on failure.
    fn send(&self, topic: &'static str, m: M) -> Result<(), PublishError>;
}

impl<M: Serialize + std::fmt::Debug> PublishExt<M> for Publisher<M> {
    fn send(&self, topic: &'static str, m: M) -> Result<(), PublishError> {
        self.publish(m).map_err(|e| PublishError {
            topic,
            message: format!("{e:?}"),
        })
    }
}
