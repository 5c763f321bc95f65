//! Poses and time on the wire: a frame's ground truth as
//! `nav_msgs/Odometry` (REP-105 `odom` → `base_link`), poses back from it,
//! and `rosgraph_msgs/Clock`.

use snn_nav_config::Frames;
use snn_nav_msgs::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Twist, TwistWithCovariance, Vector3,
};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_session::Frame;

use crate::time::{header, time};

/// Ground-truth `nav_msgs/Odometry` of a frame (zero covariance: it is
/// exact).
pub fn odometry(f: &Frame, frames: &Frames) -> Odometry {
    let (half_s, half_c) = (f.pose.theta * 0.5).sin_cos();
    Odometry {
        header: header(f.time_ns, &frames.odom),
        child_frame_id: frames.base.clone(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Point {
                    x: f.pose.x,
                    y: f.pose.y,
                    z: 0.0,
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: half_s,
                    w: half_c,
                },
            },
            ..Default::default()
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: Vector3 {
                    x: f.twist.0,
                    y: 0.0,
                    z: 0.0,
                },
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: f.twist.1,
                },
            },
            ..Default::default()
        },
    }
}

/// The planar pose `[x, y, yaw]` of an odometry message (yaw from a
/// quaternion about z, as a planar robot's odometry has).
pub fn planar_pose(o: &Odometry) -> [f32; 3] {
    let p = &o.pose.pose;
    let yaw = 2.0 * p.orientation.z.atan2(p.orientation.w);
    [p.position.x as f32, p.position.y as f32, yaw as f32]
}

/// `rosgraph_msgs/Clock` at `ns`.
pub fn clock(ns: u64) -> Clock {
    Clock { clock: time(ns) }
}
