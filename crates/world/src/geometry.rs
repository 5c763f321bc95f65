//! Poses, colours and the analytic geometry of the world (arena, rotated
//! rectangles, discs), precomputed for speed.

use std::f64::consts::{PI, TAU};

use nalgebra::{Isometry2, Vector2};
use parry2d_f64::shape::Cuboid;
use serde::{Deserialize, Serialize};

use crate::config::ArenaConfig;
use crate::scenario::Obstacle;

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
    pub fn of(a: &ArenaConfig) -> Self {
        Bounds {
            hx: 0.5 * a.size_x,
            hy: 0.5 * a.size_y,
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

    pub fn of(o: &Obstacle) -> Self {
        Rect::new(o.center, o.half_extents, o.yaw)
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

    fn isometry(&self) -> Isometry2<f64> {
        Isometry2::new(Vector2::new(self.cx, self.cy), self.s.atan2(self.c))
    }

    /// Distance between two rectangles (0 when they touch or overlap).
    pub fn distance_to(&self, other: &Rect) -> f64 {
        // Cuboid-cuboid is always supported; be conservative regardless.
        parry2d_f64::query::distance(
            &self.isometry(),
            &self.cuboid,
            &other.isometry(),
            &other.cuboid,
        )
        .unwrap_or(0.0)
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
    pub fn new(o: &Obstacle, footprint_radius: f64) -> Self {
        let rect = Rect::of(o);
        let reach = rect.radius + footprint_radius;
        Body {
            rect,
            contact_reach2: reach * reach,
            colour: o.colour,
        }
    }
}
