//! `tf2_msgs`: the `/tf` message.

use serde::{Deserialize, Serialize};

use crate::{geometry_msgs::TransformStamped, ros_message};

/// `tf2_msgs/msg/TFMessage`: the transforms published on `/tf`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct TFMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}
ros_message!(TFMessage, "tf2_msgs", "TFMessage");
