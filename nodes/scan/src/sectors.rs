//! The pure part of the node: one sector of a laser scan reduced to the
//! reading of one ranger, with REP-117's special values. No DDS here.
//!
//! A ray belongs to the sector when its angle (`angle_min + i *
//! angle_increment`, CCW from the scanner's x axis) lies within half the
//! sector's width of its centre, compared on the circle (a sector may
//! straddle ±π). Each ray reads one of:
//!
//! * a return: finite and within `[range_min, range_max]` (and at most the
//!   node's own `max_range`, when set);
//! * too close: `-inf` (REP-117);
//! * nothing in range: `+inf`, or finite beyond the largest range;
//! * invalid: NaN, or finite below `range_min` (REP-117 says to discard
//!   such values).
//!
//! The sector reads the nearest return; `-inf` if any ray is too close
//! (nearer than any return); `+inf` if no ray returned but some ray saw
//! nothing in range; and nothing at all (no Range published) if every ray
//! is invalid, or no ray falls in the sector, so that the brain treats the
//! sensor as silent instead of as a clear path.

use std::f64::consts::{PI, TAU};

use snn_nav_msgs::sensor_msgs::LaserScan;

/// What one sector of a scan reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectorReading {
    /// A range (m), or ±inf as REP-117 has it.
    Range(f32),
    /// Every ray of the sector was invalid (NaN or below `range_min`).
    Invalid,
    /// No ray of the scan falls in the sector.
    NoRays,
}

/// The scan's geometry is unusable: the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScanError {
    /// `angle_increment` is zero, negative with `angle_max > angle_min`, or
    /// not finite.
    #[error("angle_increment {0} is not a usable step")]
    Increment(f32),
    /// `angle_min` is not finite.
    #[error("angle_min {0} is not finite")]
    AngleMin(f32),
    /// `range_min`/`range_max` are not a valid interval.
    #[error("range_min {min} and range_max {max} are not a valid interval")]
    Ranges {
        /// `range_min`.
        min: f32,
        /// `range_max`.
        max: f32,
    },
}

/// Checks what [`reduce`] relies on.
pub fn check(scan: &LaserScan) -> Result<(), ScanError> {
    if !scan.angle_min.is_finite() {
        return Err(ScanError::AngleMin(scan.angle_min));
    }
    let inc = scan.angle_increment;
    if !inc.is_finite() || inc == 0.0 {
        return Err(ScanError::Increment(inc));
    }
    let (min, max) = (scan.range_min, scan.range_max);
    if !(min.is_finite() && max.is_finite() && min >= 0.0 && max > min) {
        return Err(ScanError::Ranges { min, max });
    }
    Ok(())
}

/// Signed difference `a - b` wrapped to (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI { d - TAU } else { d }
}

/// The reading of the sector centred on `angle` (rad) with `width` (rad);
/// returns beyond `max_range` (m; 0: the scan's `range_max`) read `+inf`.
/// The scan must pass [`check`].
pub fn reduce(scan: &LaserScan, angle: f64, width: f64, max_range: f64) -> SectorReading {
    let far = if max_range > 0.0 {
        max_range.min(f64::from(scan.range_max))
    } else {
        f64::from(scan.range_max)
    };
    let near = f64::from(scan.range_min);
    let half = 0.5 * width;
    let (mut nearest, mut too_close, mut clear, mut any) = (f64::INFINITY, false, false, false);
    for (i, &r) in scan.ranges.iter().enumerate() {
        let a = f64::from(scan.angle_min) + i as f64 * f64::from(scan.angle_increment);
        if angle_diff(a, angle).abs() > half {
            continue;
        }
        any = true;
        let r = f64::from(r);
        if r == f64::NEG_INFINITY {
            too_close = true;
        } else if r == f64::INFINITY || (r.is_finite() && r > far) {
            clear = true;
        } else if r.is_finite() && r >= near {
            nearest = nearest.min(r);
        }
        // NaN and finite below range_min: discarded (REP-117).
    }
    if !any {
        SectorReading::NoRays
    } else if too_close {
        SectorReading::Range(f32::NEG_INFINITY)
    } else if nearest.is_finite() {
        SectorReading::Range(nearest as f32)
    } else if clear {
        SectorReading::Range(f32::INFINITY)
    } else {
        SectorReading::Invalid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 360 rays, one per degree from -180°, all reading `r`.
    fn scan(r: f32) -> LaserScan {
        LaserScan {
            angle_min: -PI as f32,
            angle_max: (PI - PI / 180.0) as f32,
            angle_increment: (PI / 180.0) as f32,
            range_min: 0.12,
            range_max: 3.5,
            ranges: vec![r; 360],
            ..LaserScan::default()
        }
    }

    fn at(s: &mut LaserScan, deg: i32, r: f32) {
        s.ranges[(deg + 180) as usize] = r;
    }

    #[test]
    fn nearest_return_within_the_sector_only() {
        let mut s = scan(f32::INFINITY);
        at(&mut s, 20, 1.5);
        at(&mut s, 30, 0.8);
        at(&mut s, 60, 0.2); // outside a ±15° sector around 23°
        assert!(check(&s).is_ok());
        let left = reduce(&s, 0.4, 0.52, 0.0);
        assert_eq!(left, SectorReading::Range(0.8));
        // The right sector sees nothing: +inf (REP-117).
        assert_eq!(
            reduce(&s, -0.4, 0.52, 0.0),
            SectorReading::Range(f32::INFINITY)
        );
    }

    #[test]
    fn rep117_values() {
        let mut s = scan(f32::INFINITY);
        at(&mut s, 23, f32::NEG_INFINITY);
        at(&mut s, 25, 0.5);
        assert_eq!(
            reduce(&s, 0.4, 0.52, 0.0),
            SectorReading::Range(f32::NEG_INFINITY),
            "too close beats any return"
        );
        // Beyond the node's max_range: nothing in range.
        let mut s = scan(f32::INFINITY);
        at(&mut s, 23, 2.0);
        assert_eq!(
            reduce(&s, 0.4, 0.52, 1.0),
            SectorReading::Range(f32::INFINITY)
        );
        assert_eq!(reduce(&s, 0.4, 0.52, 0.0), SectorReading::Range(2.0));
        // NaN and below range_min are discarded; all discarded: invalid.
        let mut s = scan(f32::NAN);
        assert_eq!(reduce(&s, 0.4, 0.52, 0.0), SectorReading::Invalid);
        at(&mut s, 23, 0.05);
        assert_eq!(reduce(&s, 0.4, 0.52, 0.0), SectorReading::Invalid);
        at(&mut s, 24, 0.3);
        assert_eq!(reduce(&s, 0.4, 0.52, 0.0), SectorReading::Range(0.3));
    }

    #[test]
    fn sectors_wrap_around_pi_and_may_miss_a_partial_scan() {
        let mut s = scan(f32::INFINITY);
        at(&mut s, 179, 1.0);
        at(&mut s, -179, 0.9);
        assert_eq!(reduce(&s, PI, 0.1, 0.0), SectorReading::Range(0.9));
        // A forward-only scanner (-90°..90°) has no ray behind it.
        let front = LaserScan {
            angle_min: -(PI / 2.0) as f32,
            angle_increment: (PI / 180.0) as f32,
            range_min: 0.1,
            range_max: 4.0,
            ranges: vec![1.0; 181],
            ..LaserScan::default()
        };
        assert_eq!(reduce(&front, PI, 0.5, 0.0), SectorReading::NoRays);
        // Scanners that sweep clockwise (negative increment) work too.
        let cw = LaserScan {
            angle_min: (PI / 2.0) as f32,
            angle_increment: -(PI / 180.0) as f32,
            ..front
        };
        assert!(check(&cw).is_ok());
        assert_eq!(reduce(&cw, 0.4, 0.52, 0.0), SectorReading::Range(1.0));
    }

    #[test]
    fn unusable_geometry_is_named() {
        let mut s = scan(1.0);
        s.angle_increment = 0.0;
        assert_eq!(check(&s), Err(ScanError::Increment(0.0)));
        let mut s = scan(1.0);
        s.range_max = s.range_min;
        assert!(matches!(check(&s), Err(ScanError::Ranges { .. })));
        let mut s = scan(1.0);
        s.angle_min = f32::NAN;
        assert!(check(&s).unwrap_err().to_string().contains("angle_min"));
    }
}
