//! `nav_msgs`: odometry.

use serde::{Deserialize, Serialize};

use crate::{
    geometry_msgs::{PoseWithCovariance, TwistWithCovariance},
    ros_message,
    std_msgs::Header,
};

/// `nav_msgs/msg/Odometry`: estimated pose and velocity.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Odometry {
    /// Stamp, and the frame of `pose` (REP-105: `odom`).
    pub header: Header,
    /// The frame of `twist` (REP-105: `base_link`).
    pub child_frame_id: String,
    /// Pose of `child_frame_id` in `header.frame_id`.
    pub pose: PoseWithCovariance,
    /// Velocity, expressed in `child_frame_id`.
    pub twist: TwistWithCovariance,
}
ros_message!(Odometry, "nav_msgs", "Odometry");
