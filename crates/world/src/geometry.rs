//! Poses, colours and the analytic geometry of the world (arena, rotated
//! rectangles, discs), precomputed for speed.
//!
//! This is the crate's ground floor: it imports none of its other modules.
//! Constructors take plain dimensions and poses; the config and scenario
//! modules build these shapes from their own types.

use std::f64::consts::{PI, TAU};

use nalgebra::Vector2;
use parry2d_f64::shape::Cuboid;
use serde::{Deserialize, Serialize};

/// A planar pose in the arena (`odom`) frame: position in m, heading `theta`
/// in rad, counter-clockwise from the arena's +x axis (REP-103).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose2 {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
}

impl Pose2 {
    /// A pose from its components.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose2 { x, y, theta }
    }

    /// Whether all three components are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// A colour, components in [0, 1]. `a = 0` means "nothing" in a
/// [`ColourReading`](crate::ColourReading).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rgba {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Alpha (opacity).
    pub a: f32,
}

impl Rgba {
    /// All zero: what a colour sensor reports when it sees nothing.
    pub const NONE: Rgba = Rgba {
        r: 0.0,
        g: 0.0,
        b: 0.0,
        a: 0.0,
    };

    /// A colour from its components.
    pub const fn new(r: f32, g: f32, b: f32, a: f32) -> Self {
        Rgba { r, g, b, a }
    }
}

/// Wraps an angle into (−π, π]. Non-finite input is returned unchanged.
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    if !a.is_finite() {
        return a;
    }
    let mut r = (a + PI).rem_euclid(TAU) - PI; // [-pi, pi)
    if r <= -PI {
        r += TAU;
    }
    r
}

/// `sin(x) / x`, accurate near 0.
#[inline]
pub(crate) fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        x.sin() / x
    }
}

/// The arena's interior, axis-aligned, centred on the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    pub hx: f64,
    pub hy: f64,
}

impl Bounds {
    /// The interior of an arena of inner extents `size_x` × `size_y`, m.
    pub fn new(size_x: f64, size_y: f64) -> Self {
        Bounds {
            hx: 0.5 * size_x,
            hy: 0.5 * size_y,
        }
    }

    /// Distance from (x, y) to the nearest wall (negative outside).
    #[inline]
    pub fn wall_distance(&self, x: f64, y: f64) -> f64 {
        (self.hx - x.abs()).min(self.hy - y.abs())
    }
}

/// Rotated rectangle with its local frame precomputed.
#[derive(Debug, Clone)]
pub(crate) struct Rect {
    pub cx: f64,
    pub cy: f64,
    /// cos and sin of the rectangle's yaw.
    pub c: f64,
    pub s: f64,
    pub hx: f64,
    pub hy: f64,
    /// Radius of the circumscribed circle.
    pub radius: f64,
    pub cuboid: Cuboid,
}

impl Rect {
    pub fn new(center: [f64; 2], half_extents: [f64; 2], yaw: f64) -> Self {
        let (s, c) = yaw.sin_cos();
        Rect {
            cx: center[0],
            cy: center[1],
            c,
            s,
            hx: half_extents[0],
            hy: half_extents[1],
            radius: half_extents[0].hypot(half_extents[1]),
            cuboid: Cuboid::new(Vector2::new(half_extents[0], half_extents[1])),
        }
    }

    /// A world point in the rectangle's frame.
    #[inline]
    pub fn to_local(&self, x: f64, y: f64) -> (f64, f64) {
        let dx = x - self.cx;
        let dy = y - self.cy;
        (self.c * dx + self.s * dy, -self.s * dx + self.c * dy)
    }

    /// A world direction in the rectangle's frame.
    #[inline]
    pub fn dir_to_local(&self, dx: f64, dy: f64) -> (f64, f64) {
        (self.c * dx + self.s * dy, -self.s * dx + self.c * dy)
    }

    /// Signed distance from a point to the rectangle (negative inside).
    #[inline]
    pub fn signed_distance(&self, x: f64, y: f64) -> f64 {
        let (lx, ly) = self.to_local(x, y);
        let qx = lx.abs() - self.hx;
        let qy = ly.abs() - self.hy;
        let ox = qx.max(0.0);
        let oy = qy.max(0.0);
        (ox * ox + oy * oy).sqrt() + qx.max(qy).min(0.0)
    }

    /// Whether a disc of radius `r` centred at (x, y) touches or overlaps the
    /// rectangle. No square root; `r2 = r²`, `reach2 = (radius + r)²`.
    #[inline]
    pub fn touches_disc(&self, x: f64, y: f64, r: f64, r2: f64, reach2: f64) -> bool {
        let dx = x - self.cx;
        let dy = y - self.cy;
        if dx * dx + dy * dy > reach2 {
            return false;
        }
        let lx = self.c * dx + self.s * dy;
        let ly = -self.s * dx + self.c * dy;
        let qx = lx.abs() - self.hx;
        let qy = ly.abs() - self.hy;
        if qx > r || qy > r {
            return false;
        }
        let ox = qx.max(0.0);
        let oy = qy.max(0.0);
        ox * ox + oy * oy <= r2
    }

    /// Half extents of the rectangle's axis-aligned bounding box.
    pub fn aabb_half_extents(&self) -> (f64, f64) {
        let (c, s) = (self.c.abs(), self.s.abs());
        (c * self.hx + s * self.hy, s * self.hx + c * self.hy)
    }

    /// The four corners in the world.
    fn corners(&self) -> [(f64, f64); 4] {
        [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].map(|(sx, sy)| {
            let (lx, ly) = (sx * self.hx, sy * self.hy);
            (
                self.cx + self.c * lx - self.s * ly,
                self.cy + self.s * lx + self.c * ly,
            )
        })
    }

    /// Distance from a point to the rectangle (0 inside).
    fn point_distance(&self, x: f64, y: f64) -> f64 {
        self.signed_distance(x, y).max(0.0)
    }

    /// Whether one of this rectangle's axes separates it from `other`.
    fn separates(&self, other: &Rect) -> bool {
        [(self.c, self.s, self.hx), (-self.s, self.c, self.hy)]
            .iter()
            .any(|&(nx, ny, h)| {
                let centre = (other.cx - self.cx) * nx + (other.cy - self.cy) * ny;
                let (ox, oy) = (other.c * nx + other.s * ny, -other.s * nx + other.c * ny);
                let reach = other.hx * ox.abs() + other.hy * oy.abs();
                centre.abs() > h + reach
            })
    }

    /// Exact distance between two rectangles (0 when they touch or overlap).
    ///
    /// Separating-axis test on the four edge normals; when separated, the
    /// distance of two convex polygons is attained at a vertex of one of
    /// them. (parry2d 0.25's cuboid-cuboid `query::distance` is not used: it
    /// overestimates some gaps, dimforge/parry#431.)
    pub fn distance_to(&self, other: &Rect) -> f64 {
        if !(self.separates(other) || other.separates(self)) {
            return 0.0;
        }
        let a = self
            .corners()
            .iter()
            .map(|&(x, y)| other.point_distance(x, y))
            .fold(f64::INFINITY, f64::min);
        other
            .corners()
            .iter()
            .map(|&(x, y)| self.point_distance(x, y))
            .fold(a, f64::min)
    }

    /// Whether the two rectangles are disjoint and at least `gap` apart
    /// (cheap circumscribed-circle test first).
    pub fn gap_at_least(&self, other: &Rect, gap: f64) -> bool {
        let dx = self.cx - other.cx;
        let dy = self.cy - other.cy;
        let reach = self.radius + other.radius + gap;
        if dx * dx + dy * dy >= reach * reach {
            return true;
        }
        let d = self.distance_to(other);
        d >= gap && d > 0.0
    }

    /// Whether the rectangle lies inside the arena with at least `margin` to every wall.
    pub fn inside(&self, b: &Bounds, margin: f64) -> bool {
        let (ex, ey) = self.aabb_half_extents();
        self.cx.abs() + ex + margin <= b.hx && self.cy.abs() + ey + margin <= b.hy
    }
}

/// An obstacle as the world uses it: its rectangle, the squared distance
/// within which the robot's footprint may touch it, and its colour.
#[derive(Debug, Clone)]
pub(crate) struct Body {
    pub rect: Rect,
    /// (circumscribed radius + footprint radius)².
    pub contact_reach2: f64,
    pub colour: Rgba,
}

impl Body {
    /// A body of shape `rect` and colour `colour`, for a robot footprint of
    /// radius `footprint_radius`.
    pub fn new(rect: Rect, colour: Rgba, footprint_radius: f64) -> Self {
        let reach = rect.radius + footprint_radius;
        Body {
            rect,
            contact_reach2: reach * reach,
            colour,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_distance_is_symmetric_and_exact() {
        // The case that parry2d 0.25 gets wrong (0.374 one way, 0.248 the other).
        let a = Rect::new(
            [-0.48887502329071264, 0.6972771462717751],
            [0.19818607771023408, 0.2543569655063082],
            0.0,
        );
        let b = Rect::new(
            [0.18842868923627187, 1.0124213773728874],
            [0.23067376097624598, 0.21849815335494213],
            0.0,
        );
        let gap = (b.cx - a.cx) - a.hx - b.hx;
        assert!((a.distance_to(&b) - gap).abs() < 1e-15);
        assert!((b.distance_to(&a) - gap).abs() < 1e-15);
        // Corner to corner, rotated.
        let c = Rect::new([0.0, 0.0], [1.0, 1.0], 0.0);
        let d = Rect::new(
            [3.0 + 2f64.sqrt(), 3.0],
            [1.0, 1.0],
            std::f64::consts::FRAC_PI_4,
        );
        let expect = (3.0 - 1.0f64).hypot(2.0) - 0.0; // corner (1,1) to left corner (3, 3)
        assert!(
            (c.distance_to(&d) - expect).abs() < 1e-12,
            "{}",
            c.distance_to(&d)
        );
        // Crossing (plus sign): no vertex inside the other, still overlapping.
        let h = Rect::new([0.0, 0.0], [2.0, 0.1], 0.0);
        let v = Rect::new([0.0, 0.0], [0.1, 2.0], 0.0);
        assert_eq!(h.distance_to(&v), 0.0);
        assert!(!h.gap_at_least(&v, 0.0));
    }

    #[test]
    fn disc_contact_matches_signed_distance() {
        let r = Rect::new([0.3, -0.2], [0.4, 0.1], 0.7);
        let fr = 0.105;
        let reach2 = (r.radius + fr).powi(2);
        let mut n = 0;
        for i in 0..200 {
            for j in 0..200 {
                let x = -1.0 + 0.01 * f64::from(i);
                let y = -1.2 + 0.01 * f64::from(j);
                let d = r.signed_distance(x, y) - fr;
                if d.abs() < 1e-9 {
                    continue;
                }
                assert_eq!(
                    r.touches_disc(x, y, fr, fr * fr, reach2),
                    d < 0.0,
                    "{x} {y}"
                );
                n += usize::from(d < 0.0);
            }
        }
        assert!(n > 100);
    }

    #[test]
    fn wrap_angle_range() {
        for a in [-10.0, -PI, -3.0, 0.0, 3.0, PI, 4.0, 1e6, -1e6] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
        assert_eq!(wrap_angle(-PI), PI);
        assert!(wrap_angle(f64::NAN).is_nan());
    }
}
