//! Publishing with an error that names the topic, and the publisher that
//! may copy what it publishes to a [`Tap`].

use ros2_client::Publisher;
use serde::Serialize;

use crate::tap::Tap;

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

/// A node's publisher ([`crate::RosNode::publisher`]): ros2-client's, and
/// the node's [`Tap`] channel when the node has a tap that takes this
/// topic.
pub struct Pub<M: Serialize> {
    inner: Publisher<M>,
    tap: Option<(Tap, u32)>,
}

impl<M: Serialize> Pub<M> {
    pub(crate) fn new(inner: Publisher<M>, tap: Option<(Tap, u32)>) -> Self {
        Self { inner, tap }
    }

    /// The ros2-client publisher.
    pub fn inner(&self) -> &Publisher<M> {
        &self.inner
    }

    /// The ros2-client publisher, untapped.
    pub fn into_inner(self) -> Publisher<M> {
        self.inner
    }

    /// Whether what this publisher sends is copied to a tap.
    pub fn is_tapped(&self) -> bool {
        self.tap.is_some()
    }
}

impl<M: Serialize> Pub<M> {
    /// Publishes `m` (and copies it to the tap, if any), as ros2-client's
    /// `publish`.
    pub fn publish(&self, m: M) -> ros2_client::WriteResult<(), M> {
        if let Some((tap, channel)) = &self.tap {
            // Serialized before it is handed to DDS (which takes it); a
            // message that does not serialize fails the publish below too.
            if let Ok(cdr) = snn_nav_msgs::to_cdr(&m) {
                tap.message(*channel, cdr);
            }
        }
        self.inner.publish(m)
    }
}

impl<M: Serialize + std::fmt::Debug> PublishExt<M> for Pub<M> {
    fn send(&self, topic: &'static str, m: M) -> Result<(), PublishError> {
        self.publish(m).map_err(|e| PublishError {
            topic,
            message: format!("{e:?}"),
        })
    }
}
