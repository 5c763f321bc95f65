//! `builtin_interfaces`: time stamps and durations as ROS 2 puts them on the
//! wire (seconds and nanoseconds).

use serde::{Deserialize, Serialize};

use crate::ros_message;

const NANOS_PER_SEC: i64 = 1_000_000_000;

/// `builtin_interfaces/msg/Time`: a point in time, `sec` seconds plus
/// `nanosec` (0..1e9) nanoseconds since the epoch of its clock (the Unix
/// epoch for system time, the start of the simulation for sim time).
#[derive(
    Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default,
)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds past `sec`, in `0..1_000_000_000`.
    pub nanosec: u32,
}
ros_message!(Time, "builtin_interfaces", "Time");

/// `builtin_interfaces/msg/Duration`: a signed span of time, `sec` seconds
/// plus `nanosec` (0..1e9) nanoseconds (so -0.5 s is `sec = -1`,
/// `nanosec = 500_000_000`).
#[derive(
    Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default,
)]
pub struct Duration {
    /// Whole seconds (floor).
    pub sec: i32,
    /// Nanoseconds past `sec`, in `0..1_000_000_000`.
    pub nanosec: u32,
}
ros_message!(Duration, "builtin_interfaces", "Duration");

/// Splits nanoseconds into (floor seconds, nanoseconds in 0..1e9), saturating
/// the seconds to the `i32` range as rclcpp does.
fn split_nanos(nanos: i64) -> (i32, u32) {
    let sec = nanos.div_euclid(NANOS_PER_SEC);
    let nanosec = nanos.rem_euclid(NANOS_PER_SEC) as u32;
    if sec > i64::from(i32::MAX) {
        (i32::MAX, 999_999_999)
    } else if sec < i64::from(i32::MIN) {
        (i32::MIN, 0)
    } else {
        (sec as i32, nanosec)
    }
}

macro_rules! time_conversions {
    ($ty:ident) => {
        impl $ty {
            /// Zero.
            pub const ZERO: $ty = $ty { sec: 0, nanosec: 0 };

            /// From a nanosecond count (saturating at the `i32` seconds range).
            pub fn from_nanos(nanos: i64) -> Self {
                let (sec, nanosec) = split_nanos(nanos);
                $ty { sec, nanosec }
            }

            /// As a nanosecond count.
            pub fn to_nanos(self) -> i64 {
                i64::from(self.sec) * NANOS_PER_SEC + i64::from(self.nanosec)
            }

            /// From seconds, rounded to the nearest nanosecond (saturating;
            /// NaN gives zero).
            pub fn from_secs_f64(secs: f64) -> Self {
                // `as` saturates and maps NaN to 0.
                Self::from_nanos((secs * 1e9).round() as i64)
            }

            /// As seconds.
            pub fn as_secs_f64(self) -> f64 {
                f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
            }
        }
    };
}
time_conversions!(Time);
time_conversions!(Duration);

impl From<ros2_client::builtin_interfaces::Time> for Time {
    fn from(t: ros2_client::builtin_interfaces::Time) -> Self {
        Time::from_nanos(t.to_nanos())
    }
}

impl From<Time> for ros2_client::builtin_interfaces::Time {
    fn from(t: Time) -> Self {
        ros2_client::builtin_interfaces::Time::from_nanos(t.to_nanos())
    }
}

impl From<ros2_client::ROSTime> for Time {
    fn from(t: ros2_client::ROSTime) -> Self {
        Time::from_nanos(t.to_nanos())
    }
}

impl From<std::time::Duration> for Duration {
    fn from(d: std::time::Duration) -> Self {
        Duration::from_nanos(i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanos_split_floors_negative_times() {
        let d = Duration::from_nanos(-500_000_000);
        assert_eq!((d.sec, d.nanosec), (-1, 500_000_000));
        assert_eq!(d.to_nanos(), -500_000_000);
        assert_eq!(
            Time::from_secs_f64(1.25),
            Time {
                sec: 1,
                nanosec: 250_000_000
            }
        );
        assert_eq!(Time::from_secs_f64(1.25).as_secs_f64(), 1.25);
    }

    #[test]
    fn saturates_outside_i32_seconds() {
        assert_eq!(
            Time::from_nanos(i64::MAX),
            Time {
                sec: i32::MAX,
                nanosec: 999_999_999
            }
        );
        assert_eq!(Time::from_nanos(i64::MIN).sec, i32::MIN);
        assert_eq!(Time::from_secs_f64(f64::NAN), Time::ZERO);
    }

    #[test]
    fn converts_from_ros2_client_time() {
        let t = ros2_client::builtin_interfaces::Time::from_nanos(3_000_000_007);
        assert_eq!(Time::from(t), Time { sec: 3, nanosec: 7 });
        assert_eq!(
            ros2_client::builtin_interfaces::Time::from(Time::from(t)),
            t
        );
    }
}
