//! A ROS 2 node handle that creates publishers and subscriptions by ROS
//! name, resolved against the node's namespace and remapped.

use ros2_client::{
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions, QosProfile, Subscription,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::names::{
    NameError, RemapRule, fully_qualified, resolve_remapped, validate_namespace, validate_node_name,
};
use crate::publish::Pub;
use crate::tap::Tap;

/// Why a node, publisher or subscription could not be created.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// A name is invalid.
    #[error(transparent)]
    Name(#[from] NameError),
    /// ros2-client refused.
    #[error("{what}: {message}")]
    Create {
        /// What was being created.
        what: String,
        /// ros2-client's message.
        message: String,
    },
}

/// A node with its namespace and remap rules.
///
/// ros2-client's own `/rosout` writer is always disabled
/// (`NodeOptions::enable_rosout(false)`, see [`crate::rosout`]); the node
/// that a [`NodeProcess`](crate::process::NodeProcess) was started for
/// publishes the process's log records on `/rosout` instead.
pub struct RosNode {
    // Declared first, so dropped first: the `/rosout` writer goes before
    // the node.
    _rosout: Option<crate::rosout::Attachment>,
    node: Node,
    namespace: String,
    name: String,
    remaps: Vec<RemapRule>,
    tap: Option<Tap>,
}

impl RosNode {
    /// Creates node `name` in `namespace` on `ctx`.
    pub fn new(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        options: NodeOptions,
    ) -> Result<Self, NodeError> {
        validate_namespace(namespace)?;
        validate_node_name(name)?;
        let node_name = NodeName::new(namespace, name).map_err(|e| NodeError::Create {
            what: format!("node name {namespace}/{name}"),
            message: format!("{e:?}"),
        })?;
        let mut node = ctx
            .new_node(node_name, options.enable_rosout(false))
            .map_err(|e| NodeError::Create {
                what: format!("node {name}"),
                message: format!("{e:?}"),
            })?;
        let rosout = crate::rosout::attach(ctx, &mut node, &fully_qualified(namespace, name))
            .map_err(|message| NodeError::Create {
                what: format!("{} writer of node {name}", crate::rosout::TOPIC),
                message,
            })?;
        Ok(Self {
            _rosout: rosout,
            node,
            namespace: namespace.to_owned(),
            name: name.to_owned(),
            remaps,
            tap: None,
        })
    }

    /// Copies what the publishers created from now on publish to `tap`
    /// (those on topics it takes), as well as to DDS.
    pub fn set_tap(&mut self, tap: Option<Tap>) {
        self.tap = tap;
    }

    /// The node's namespace.
    pub fn namespace(&self) -> &str {
        &self.namespace
    }

    /// The node's base name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The fully resolved, remapped ROS name of `topic`.
    pub fn resolve(&self, topic: &str) -> Result<String, NameError> {
        resolve_remapped(topic, &self.namespace, &self.name, &self.remaps)
    }

    fn topic(
        &mut self,
        topic: &str,
        type_name: MessageTypeName,
        qos: &QosProfile,
    ) -> Result<(String, rustdds::Topic), NodeError> {
        let resolved = self.resolve(topic)?;
        let name = Name::parse(&resolved).map_err(|e| NodeError::Create {
            what: format!("topic name {resolved}"),
            message: format!("{e:?}"),
        })?;
        let t = self
            .node
            .create_topic(&name, type_name, qos)
            .map_err(|e| NodeError::Create {
                what: format!("topic {resolved}"),
                message: e.to_string(),
            })?;
        Ok((resolved, t))
    }

    /// A publisher on `topic` (a ROS name, resolved and remapped), tapped
    /// when the node has a tap ([`RosNode::set_tap`]) that takes it.
    pub fn publisher<T: Serialize>(
        &mut self,
        topic: &str,
        type_name: MessageTypeName,
        qos: QosProfile,
    ) -> Result<Pub<T>, NodeError> {
        let (resolved, t) = self.topic(topic, type_name, &qos)?;
        let inner = self
            .node
            .create_publisher(&t, Some(qos))
            .map_err(|e| NodeError::Create {
                what: format!("publisher on {resolved}"),
                message: e.to_string(),
            })?;
        let tap = self.tap.as_ref().and_then(|tap| {
            tap.channel(&resolved, std::any::type_name::<T>())
                .map(|c| (tap.clone(), c))
        });
        Ok(Pub::new(inner, tap))
    }

    /// A subscription to `topic` (a ROS name, resolved and remapped).
    pub fn subscription<T: DeserializeOwned + 'static>(
        &mut self,
        topic: &str,
        type_name: MessageTypeName,
        qos: QosProfile,
    ) -> Result<Subscription<T>, NodeError> {
        let (resolved, t) = self.topic(topic, type_name, &qos)?;
        self.node
            .create_subscription(&t, Some(qos))
            .map_err(|e| NodeError::Create {
                what: format!("subscription to {resolved}"),
                message: e.to_string(),
            })
    }

    /// The underlying ros2-client node.
    pub fn inner(&self) -> &Node {
        &self.node
    }

    /// The underlying ros2-client node, mutably (for its spinner).
    pub fn inner_mut(&mut self) -> &mut Node {
        &mut self.node
    }
}
