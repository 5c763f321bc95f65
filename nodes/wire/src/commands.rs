//! Wheel commands on the wire: `geometry_msgs/Twist` (or `TwistStamped`)
//! on `cmd_vel`, `std_msgs/Float64MultiArray` `[left, right]` (rad/s) on
//! `wheel_commands`, and the brain's actions as twists.

use snn_nav_brain::Action;
use snn_nav_msgs::geometry_msgs::{Twist, TwistStamped, Vector3};
use snn_nav_msgs::std_msgs::Float64MultiArray;
use snn_nav_session::Command;
use snn_nav_world::WheelSpeeds;

use crate::time::header;

/// Why a command from the network was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum BadCommand {
    /// A field is NaN or infinite.
    #[error("non-finite {field} = {value}")]
    NonFinite {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A per-wheel array does not hold exactly two speeds.
    #[error("expected 2 wheel speeds [left, right] in rad/s, got {0}")]
    WrongLength(usize),
}

fn finite(field: &'static str, value: f64) -> Result<f64, BadCommand> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BadCommand::NonFinite { field, value })
    }
}

/// A `Twist` as a command: only linear.x and angular.z matter to a
/// differential drive; the other components are ignored (as
/// diff_drive_controller does) but must still be finite.
pub fn twist_command(t: &Twist) -> Result<Command, BadCommand> {
    finite("linear.y", t.linear.y)?;
    finite("linear.z", t.linear.z)?;
    finite("angular.x", t.angular.x)?;
    finite("angular.y", t.angular.y)?;
    Ok(Command::Twist {
        linear: finite("linear.x", t.linear.x)?,
        angular: finite("angular.z", t.angular.z)?,
    })
}

/// A `Float64MultiArray` `[left, right]` (rad/s) as a command.
pub fn wheels_command(a: &Float64MultiArray) -> Result<Command, BadCommand> {
    match a.data.as_slice() {
        [l, r] => Ok(Command::Wheels(WheelSpeeds {
            left: finite("data[0] (left)", *l)?,
            right: finite("data[1] (right)", *r)?,
        })),
        d => Err(BadCommand::WrongLength(d.len())),
    }
}

/// The `Twist` of a brain's action (forward speed, turn rate).
pub fn twist(a: Action) -> Twist {
    Twist {
        linear: Vector3 {
            x: a.linear,
            y: 0.0,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: a.angular,
        },
    }
}

/// The `TwistStamped` of a brain's action, stamped with the time of the
/// sensor frame it answers, in `frame` (the robot's `base_link`).
pub fn twist_stamped(a: Action, ns: u64, frame: &str) -> TwistStamped {
    TwistStamped {
        header: header(ns, frame),
        twist: twist(a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_commands_are_named() {
        let mut t = Twist::default();
        t.linear.x = f64::NAN;
        assert_eq!(
            twist_command(&t).unwrap_err().to_string(),
            "non-finite linear.x = NaN"
        );
        let a = Float64MultiArray {
            data: vec![1.0, 2.0, 3.0],
            ..Default::default()
        };
        assert_eq!(wheels_command(&a), Err(BadCommand::WrongLength(3)));
        let a = Float64MultiArray {
            data: vec![1.0, f64::INFINITY],
            ..Default::default()
        };
        assert!(
            wheels_command(&a)
                .unwrap_err()
                .to_string()
                .contains("right")
        );
    }

    #[test]
    fn actions_round_trip_through_twists() {
        let a = Action {
            linear: 0.2,
            angular: -0.7,
        };
        assert_eq!(
            twist_command(&twist(a)),
            Ok(Command::Twist {
                linear: 0.2,
                angular: -0.7
            })
        );
        let s = twist_stamped(a, 1_500_000_000, "base_link");
        assert_eq!(s.header.frame_id, "base_link");
        assert_eq!(s.header.stamp.sec, 1);
        assert_eq!(s.twist, twist(a));
    }
}
