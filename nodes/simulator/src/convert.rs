//! From the session's frames and events to ROS 2 messages, and from
//! commands on the wire to session commands.

use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Twist, TwistWithCovariance, Vector3,
};
use snn_nav_msgs::msg::{ColourReading, EpisodeEvent, Reward};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{ColorRGBA, Float64MultiArray, Header};
use snn_nav_reward::Cause;
use snn_nav_session::{Command, Event, Frame};
use snn_nav_world::{Outcome, RangeReading, WheelSpeeds};

use crate::params::Frames;

/// `builtin_interfaces/Time` of a simulated time in ns.
pub fn time(ns: u64) -> Time {
    Time {
        sec: (ns / 1_000_000_000).min(i32::MAX as u64) as i32,
        nanosec: (ns % 1_000_000_000) as u32,
    }
}

/// Simulated ns of a `builtin_interfaces/Time` (negative times clamp to 0).
pub fn time_ns(t: &Time) -> u64 {
    (t.sec.max(0) as u64) * 1_000_000_000 + u64::from(t.nanosec.min(999_999_999))
}

fn header(ns: u64, frame: &str) -> Header {
    Header {
        stamp: time(ns),
        frame_id: frame.to_owned(),
    }
}

/// `sensor_msgs/Range` of one ultrasonic reading.
pub fn range(ns: u64, frame: &str, r: &RangeReading, noise_std: f64) -> Range {
    Range {
        header: header(ns, frame),
        radiation_type: Range::ULTRASOUND,
        field_of_view: r.field_of_view,
        min_range: r.min_range,
        max_range: r.max_range,
        range: r.range,
        variance: (noise_std * noise_std) as f32,
    }
}

/// `snn_nav_msgs/ColourReading` of one colour reading.
pub fn colour(
    ns: u64,
    frame: &str,
    c: &snn_nav_world::ColourReading,
    field_of_view: f64,
    max_range: f64,
) -> ColourReading {
    ColourReading {
        header: header(ns, frame),
        colour: ColorRGBA {
            r: c.colour.r,
            g: c.colour.g,
            b: c.colour.b,
            a: c.colour.a,
        },
        intensity: c.intensity,
        field_of_view: field_of_view as f32,
        min_range: 0.0,
        max_range: max_range as f32,
    }
}

/// Ground-truth `nav_msgs/Odometry` (zero covariance: it is exact).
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

/// `rosgraph_msgs/Clock`.
pub fn clock(ns: u64) -> Clock {
    Clock { clock: time(ns) }
}

/// `snn_nav_msgs/Reward` of the frame's verdict.
pub fn reward(f: &Frame, frame_id: &str) -> Reward {
    Reward {
        header: header(f.time_ns, frame_id),
        reward: f.reward.value as f32,
        cause: match f.reward.cause {
            Cause::None => Reward::NONE,
            Cause::TargetReached => Reward::TARGET_REACHED,
            Cause::Collision => Reward::COLLISION,
            Cause::ObstacleNear => Reward::OBSTACLE_NEAR,
            Cause::Shaping => Reward::SHAPING,
        },
    }
}

/// `snn_nav_msgs/EpisodeEvent` of a session event (`None` for `Finished`).
pub fn episode_event(e: &Event, ns: u64, phase: &str, frame_id: &str) -> Option<EpisodeEvent> {
    let mut m = EpisodeEvent {
        header: header(ns, frame_id),
        phase: phase.to_owned(),
        ..Default::default()
    };
    match e {
        Event::Started {
            episode,
            scenario_seed,
            start,
            target,
        } => {
            m.episode = *episode;
            m.event = EpisodeEvent::STARTED;
            m.scenario_seed = scenario_seed.unwrap_or(0);
            m.start_x = start.x;
            m.start_y = start.y;
            m.start_theta = start.theta;
            m.target_x = target[0];
            m.target_y = target[1];
        }
        Event::Ended {
            episode,
            outcome,
            stats,
            scenario_seed,
            distance_to_target,
        } => {
            m.episode = *episode;
            m.distance_to_target = *distance_to_target;
            m.event = match outcome {
                Outcome::Reached => EpisodeEvent::REACHED,
                Outcome::Collided => EpisodeEvent::COLLIDED,
                Outcome::TimedOut => EpisodeEvent::TIMED_OUT,
            };
            m.scenario_seed = scenario_seed.unwrap_or(0);
            m.duration = stats.elapsed;
            m.path_length = stats.path_length;
            m.straight_line_distance = stats.straight_line_distance;
        }
        Event::Truncated {
            episode,
            stats,
            scenario_seed,
            distance_to_target,
        } => {
            m.episode = *episode;
            m.distance_to_target = *distance_to_target;
            m.event = EpisodeEvent::TRUNCATED;
            m.scenario_seed = scenario_seed.unwrap_or(0);
            m.duration = stats.elapsed;
            m.path_length = stats.path_length;
            m.straight_line_distance = stats.straight_line_distance;
        }
        Event::Finished => return None,
    }
    Some(m)
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_round_trip() {
        for ns in [0, 1, 999_999_999, 1_000_000_000, 123_456_789_012] {
            assert_eq!(time_ns(&time(ns)), ns);
        }
        assert_eq!(
            time(1_500_000_000),
            Time {
                sec: 1,
                nanosec: 500_000_000
            }
        );
    }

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
}
