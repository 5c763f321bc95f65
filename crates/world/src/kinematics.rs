//! Differential-drive kinematics with exact arc integration.
//!
//! With wheel angular speeds ω_L, ω_R (rad/s), wheel radius r and axle length
//! b, the body twist is v = r (ω_L + ω_R) / 2 (m/s, forward) and
//! ω = r (ω_R − ω_L) / b (rad/s, counter-clockwise). For constant wheel speeds
//! over a time t the robot moves on an exact circular arc: with h = ω t / 2,
//! the displacement is the chord v t · sinc(h) along the mid-heading θ + h,
//! and the heading turns by 2h. `sinc` is evaluated by its series near 0, so
//! straight motion (ω = 0) needs no special case and never divides by ~0.

use serde::{Deserialize, Serialize};

use crate::config::RobotConfig;
use crate::geometry::{Pose2, sinc, wrap_angle};

/// Wheel angular speeds, rad/s (positive drives the robot forward).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSpeeds {
    /// Left wheel, rad/s.
    pub left: f64,
    /// Right wheel, rad/s.
    pub right: f64,
}

impl WheelSpeeds {
    /// Wheel speeds from their components.
    pub const fn new(left: f64, right: f64) -> Self {
        WheelSpeeds { left, right }
    }

    /// Both wheels stopped.
    pub const ZERO: WheelSpeeds = WheelSpeeds {
        left: 0.0,
        right: 0.0,
    };
}

/// The geometry of a differential drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiffDrive {
    /// Wheel radius, m.
    pub wheel_radius: f64,
    /// Distance between the wheels, m.
    pub axle_length: f64,
}

impl DiffDrive {
    /// The drive of a configured robot.
    pub fn of(robot: &RobotConfig) -> Self {
        DiffDrive {
            wheel_radius: robot.wheel_radius,
            axle_length: robot.axle_length,
        }
    }

    /// Body twist (v m/s, ω rad/s) of the given wheel speeds.
    pub fn body_twist(&self, w: WheelSpeeds) -> (f64, f64) {
        let v = 0.5 * self.wheel_radius * (w.left + w.right);
        let omega = self.wheel_radius * (w.right - w.left) / self.axle_length;
        (v, omega)
    }

    /// Wheel speeds (rad/s) that produce the body twist (v m/s, ω rad/s).
    pub fn wheel_speeds(&self, linear: f64, angular: f64) -> WheelSpeeds {
        let half = 0.5 * angular * self.axle_length;
        WheelSpeeds {
            left: (linear - half) / self.wheel_radius,
            right: (linear + half) / self.wheel_radius,
        }
    }

    /// The pose after driving with constant wheel speeds `w` for `t` seconds
    /// from `pose`, on the exact arc. The returned heading is wrapped to (−π, π].
    pub fn integrate(&self, pose: Pose2, w: WheelSpeeds, t: f64) -> Pose2 {
        let (v, omega) = self.body_twist(w);
        let (dx, dy, dtheta, _, _) = arc_step(v, omega, t);
        let (s, c) = pose.theta.sin_cos();
        Pose2 {
            x: pose.x + c * dx - s * dy,
            y: pose.y + s * dx + c * dy,
            theta: wrap_angle(pose.theta + dtheta),
        }
    }
}

/// Displacement (dx, dy) in the frame of the starting pose, heading change,
/// and sin/cos of half the heading change, of an exact arc at twist (v, ω)
/// for time t.
#[inline]
pub(crate) fn arc_step(v: f64, omega: f64, t: f64) -> (f64, f64, f64, f64, f64) {
    let dtheta = omega * t;
    let h = 0.5 * dtheta;
    let (sh, ch) = h.sin_cos();
    let sinc_h = if h.abs() < 1e-4 { sinc(h) } else { sh / h };
    let chord = v * t * sinc_h;
    (chord * ch, chord * sh, dtheta, sh, ch)
}
