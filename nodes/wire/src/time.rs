//! Simulated time on the wire: nanoseconds since the simulation started
//! (or since the Unix epoch, for wall-clock stamps) as
//! `builtin_interfaces/Time`.

use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::std_msgs::Header;

/// The `Time` of `ns` nanoseconds (saturating at the `i32` seconds range,
/// as rclcpp does).
pub fn time(ns: u64) -> Time {
    Time::from_nanos(i64::try_from(ns).unwrap_or(i64::MAX))
}

/// The nanoseconds of a `Time`. Times before zero (never sent by a clock of
/// ours, but possible from the network) clamp to 0, and a malformed
/// `nanosec` past a second to the last nanosecond of its second.
pub fn time_ns(t: &Time) -> u64 {
    Time {
        sec: t.sec.max(0),
        nanosec: t.nanosec.min(999_999_999),
    }
    .to_nanos() as u64
}

/// A header stamped `ns` in frame `frame`.
pub fn header(ns: u64, frame: &str) -> Header {
    Header {
        stamp: time(ns),
        frame_id: frame.to_owned(),
    }
}

/// The nanoseconds of a header's stamp.
pub fn stamp_ns(h: &Header) -> u64 {
    time_ns(&h.stamp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_clamps() {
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
        assert_eq!(time(u64::MAX).sec, i32::MAX);
        assert_eq!(
            time_ns(&Time {
                sec: -3,
                nanosec: 5
            }),
            5
        );
        assert_eq!(
            time_ns(&Time {
                sec: 1,
                nanosec: u32::MAX
            }),
            1_999_999_999
        );
    }
}
