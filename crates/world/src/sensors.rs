//! Ultrasonic and colour sensors.
//!
//! Each sensor sits at a fixed mount on the robot (`x`, `y`, `yaw` in
//! `base_link`). Its view is sampled by rays cast against the obstacles with
//! parry2d's local ray casts on cuboids (in each obstacle's own frame) and,
//! for ultrasound, against the arena walls (an exact slab test: the ray's
//! exit from the arena rectangle). Before casting, obstacles whose
//! circumscribed circle cannot meet the sensor's cone within its range are
//! skipped (a conservative test, so nothing visible is ever skipped).

use nalgebra::{Point2, Vector2};
use parry2d_f64::query::{Ray, RayCast};

use crate::config::SensorMount;
use crate::geometry::{Body, Bounds, Rect, Rgba};

/// Index of the left sensor in [`SensorReadings`] arrays.
pub const LEFT: usize = 0;
/// Index of the right sensor in [`SensorReadings`] arrays.
pub const RIGHT: usize = 1;

/// One ultrasonic range reading, shaped like `sensor_msgs/msg/Range`
/// (`radiation_type = ULTRASOUND`). `f32` because that message is `f32`: the
/// in-process experiment and the DDS one see bit-identical values.
///
/// `range` follows REP-117: the distance (m) from the sensor to the nearest
/// echo among its rays; `+inf` when nothing is nearer than `max_range`;
/// `-inf` when the echo (after noise, if configured) is nearer than
/// `min_range`. Ray discretisation: a flat face perpendicular to the sensor
/// axis reads its exact distance (the middle ray, with an odd ray count,
/// hits it first); in general the reading is the nearest of the sampled
/// rays, so an object between two rays can be missed or read slightly long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeReading {
    /// Range, m (or ±inf, REP-117).
    pub range: f32,
    /// `ultrasonic.min_range`, m.
    pub min_range: f32,
    /// `ultrasonic.max_range`, m.
    pub max_range: f32,
    /// `ultrasonic.field_of_view`, rad (full cone angle).
    pub field_of_view: f32,
}

/// One colour-sensor reading: the colour of the most salient visible object.
///
/// The sensor sees the target and the obstacles within `colour.max_range` and
/// its field of view; obstacles occlude (the target does not: it is a marker
/// on the floor of the arena, and walls have no colour). Salience is
///
/// `s = (1 − d / max_range) · (1 − |φ| / (field_of_view / 2))`
///
/// where, for the target, d is the distance from the sensor to the target's
/// centre and φ that centre's bearing from the sensor axis (the target is
/// seen when its centre is in range and in view and the straight line to
/// it crosses no obstacle); for an obstacle, d and φ are those of the
/// nearest hit along each of the `colour.rays` rays (at the centres of equal
/// sectors of the view), the best ray counting. `intensity` is the largest
/// salience (ties go to the target), in [0, 1], plus Gaussian noise of
/// `colour.intensity_noise_std` if configured (clipped to [0, 1]). When
/// nothing is seen, `colour` is [`Rgba::NONE`] (a = 0) and `intensity` is 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColourReading {
    /// Colour of the most salient object, or [`Rgba::NONE`].
    pub colour: Rgba,
    /// Salience of that object, in [0, 1].
    pub intensity: f32,
}

impl ColourReading {
    /// Nothing seen.
    pub const NONE: ColourReading = ColourReading {
        colour: Rgba::NONE,
        intensity: 0.0,
    };

    /// Whether something was seen.
    pub fn sees_something(&self) -> bool {
        self.colour.a > 0.0
    }
}

/// All sensor readings at one instant. Index [`LEFT`] = 0, [`RIGHT`] = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorReadings {
    /// Left and right ultrasonic ranges.
    pub ultrasonic: [RangeReading; 2],
    /// Left and right colour readings.
    pub colour: [ColourReading; 2],
}

/// One ray of a sensor, relative to its axis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RayDir {
    pub cos: f64,
    pub sin: f64,
    /// 1 − |φ| / (fov/2): the angular factor of the salience.
    pub weight: f64,
}

/// Precomputed geometry of one sensor.
#[derive(Debug, Clone)]
pub(crate) struct SensorGeom {
    pub mx: f64,
    pub my: f64,
    pub mc: f64,
    pub ms: f64,
    pub cos_half: f64,
    pub sin_half: f64,
    pub half_fov: f64,
    pub range: f64,
    pub rays: Vec<RayDir>,
}

/// How the rays sample the field of view.
#[derive(Debug, Clone, Copy)]
pub(crate) enum RayLayout {
    /// From −fov/2 to +fov/2, edges included (one ray: on the axis).
    EdgesIncluded,
    /// At the centres of `n` equal sectors.
    SectorCentres,
}

impl SensorGeom {
    pub fn new(m: &SensorMount, fov: f64, range: f64, n: u32, layout: RayLayout) -> Self {
        let half = 0.5 * fov;
        let n = n.max(1);
        let rays = (0..n)
            .map(|i| {
                let phi = match layout {
                    RayLayout::EdgesIncluded if n == 1 => 0.0,
                    RayLayout::EdgesIncluded => -half + fov * f64::from(i) / f64::from(n - 1),
                    RayLayout::SectorCentres => -half + fov * (f64::from(i) + 0.5) / f64::from(n),
                };
                let (sin, cos) = phi.sin_cos();
                RayDir {
                    cos,
                    sin,
                    weight: (1.0 - phi.abs() / half).clamp(0.0, 1.0),
                }
            })
            .collect();
        let (ms, mc) = m.yaw.sin_cos();
        let (sin_half, cos_half) = half.sin_cos();
        SensorGeom {
            mx: m.x,
            my: m.y,
            mc,
            ms,
            cos_half,
            sin_half,
            half_fov: half,
            range,
            rays,
        }
    }

    /// Sensor origin and unit axis in the world, for a robot at `r`.
    #[inline]
    pub fn frame(&self, r: &RobotAt) -> (f64, f64, f64, f64) {
        let RobotAt { x, y, c, s } = *r;
        (
            x + c * self.mx - s * self.my,
            y + s * self.mx + c * self.my,
            c * self.mc - s * self.ms,
            s * self.mc + c * self.ms,
        )
    }

    /// Whether the rectangle's circumscribed circle meets this sensor's cone
    /// within its range (conservative).
    #[inline]
    pub fn may_see(&self, ox: f64, oy: f64, ax: f64, ay: f64, r: &Rect) -> bool {
        let dx = r.cx - ox;
        let dy = r.cy - oy;
        let rho = r.radius;
        let d2 = dx * dx + dy * dy;
        let reach = self.range + rho;
        if d2 > reach * reach {
            return false;
        }
        if d2 <= rho * rho {
            return true;
        }
        // Centre in the sensor frame, folded onto the left half-plane.
        let fwd = dx * ax + dy * ay;
        let lat = (ax * dy - ay * dx).abs();
        // Inside the wedge?
        let cross = fwd * self.sin_half - lat * self.cos_half;
        if cross >= 0.0 {
            return true;
        }
        // Otherwise: distance to the wedge's boundary ray.
        let proj = fwd * self.cos_half + lat * self.sin_half;
        proj > 0.0 && -cross <= rho
    }
}

#[inline]
fn rotate(ax: f64, ay: f64, r: &RayDir) -> (f64, f64) {
    (ax * r.cos - ay * r.sin, ay * r.cos + ax * r.sin)
}

/// Whether the segment from (lx, ly) along the unit direction (dx, dy), of
/// length `len`, meets the box |x| <= hx, |y| <= hy (separating-axis test,
/// no division).
#[inline]
fn segment_meets_box(lx: f64, ly: f64, dx: f64, dy: f64, len: f64, hx: f64, hy: f64) -> bool {
    let half = 0.5 * len;
    let mx = lx + dx * half;
    let my = ly + dy * half;
    let ex = (dx * half).abs();
    let ey = (dy * half).abs();
    mx.abs() <= hx + ex
        && my.abs() <= hy + ey
        && (mx * dy - my * dx).abs() <= hx * dy.abs() + hy * dx.abs()
}

/// Distance along a unit ray (in the rectangle's frame) to the rectangle,
/// if within `max`: a cheap exact overlap test first, then parry2d's local
/// ray cast on the cuboid for the distance (0 when starting inside).
#[inline]
fn cast(rect: &Rect, lx: f64, ly: f64, dx: f64, dy: f64, max: f64) -> Option<f64> {
    // A little slack so that rounding in the prefilter never hides a hit
    // that parry would report.
    let slack = 1e-9 * (1.0 + max);
    if !segment_meets_box(lx, ly, dx, dy, max, rect.hx + slack, rect.hy + slack) {
        return None;
    }
    let ray = Ray::new(Point2::new(lx, ly), Vector2::new(dx, dy));
    rect.cuboid.cast_local_ray(&ray, max, true)
}

/// Distance along a unit ray from a point inside the arena to the walls, if
/// less than `max` (one division at most).
#[inline]
fn wall_exit(b: &Bounds, ox: f64, oy: f64, dx: f64, dy: f64, max: f64) -> Option<f64> {
    // Distances to the walls ahead along each axis (>= 0 inside the arena).
    let nx = if dx >= 0.0 { b.hx - ox } else { b.hx + ox };
    let ny = if dy >= 0.0 { b.hy - oy } else { b.hy + oy };
    let (ax, ay) = (dx.abs(), dy.abs());
    // The x wall comes first iff nx / ax < ny / ay.
    let (n, a) = if nx * ay < ny * ax {
        (nx, ax)
    } else {
        (ny, ay)
    };
    (n < max * a).then(|| n / a)
}

/// Where the robot is: position (m) and heading as its cosine and sine.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RobotAt {
    pub x: f64,
    pub y: f64,
    pub c: f64,
    pub s: f64,
}

/// Where the target is and what colour it shows.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TargetAt {
    pub at: [f64; 2],
    pub colour: Rgba,
}

/// Nearest echo (m) of an ultrasonic sensor, or `None` when nothing is
/// nearer than its range.
pub(crate) fn nearest_echo(
    g: &SensorGeom,
    bounds: &Bounds,
    bodies: &[Body],
    robot: &RobotAt,
) -> Option<f64> {
    let (ox, oy, ax, ay) = g.frame(robot);
    if !(ox.abs() < bounds.hx && oy.abs() < bounds.hy) {
        // The sensor is in (or beyond) a wall: only possible after a collision.
        return Some(0.0);
    }
    let mut best = g.range;
    let mut hit = false;
    for r in &g.rays {
        let (dx, dy) = rotate(ax, ay, r);
        if let Some(t) = wall_exit(bounds, ox, oy, dx, dy, best)
            && t < best
        {
            best = t;
            hit = true;
        }
    }
    for b in bodies {
        let rect = &b.rect;
        if !g.may_see(ox, oy, ax, ay, rect) {
            continue;
        }
        let (lx, ly) = rect.to_local(ox, oy);
        let (lax, lay) = rect.dir_to_local(ax, ay);
        for r in &g.rays {
            let (dx, dy) = rotate(lax, lay, r);
            if let Some(t) = cast(rect, lx, ly, dx, dy, best)
                && t < best
            {
                best = t;
                hit = true;
            }
        }
    }
    hit.then_some(best)
}

/// An obstacle that may be in a colour sensor's view, in its own frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalView {
    index: usize,
    lx: f64,
    ly: f64,
    lax: f64,
    lay: f64,
}

/// Most salient object of a colour sensor: (colour, salience), or `None`.
/// `scratch` is reused storage (no allocation once it has grown to the
/// number of obstacles).
pub(crate) fn most_salient(
    g: &SensorGeom,
    bodies: &[Body],
    target: &TargetAt,
    scratch: &mut Vec<LocalView>,
    robot: &RobotAt,
) -> Option<(Rgba, f64)> {
    let TargetAt {
        at: target,
        colour: target_colour,
    } = *target;
    let (ox, oy, ax, ay) = g.frame(robot);
    let range = g.range;
    scratch.clear();
    for (index, b) in bodies.iter().enumerate() {
        let rect = &b.rect;
        if g.may_see(ox, oy, ax, ay, rect) {
            let (lx, ly) = rect.to_local(ox, oy);
            let (lax, lay) = rect.dir_to_local(ax, ay);
            scratch.push(LocalView {
                index,
                lx,
                ly,
                lax,
                lay,
            });
        }
    }

    let mut best: Option<(Rgba, f64)> = None;
    let mut best_sal = 0.0;

    // The target first: seen if its centre is in range and view and not
    // occluded. Its salience then bounds the obstacle search below.
    let dx = target[0] - ox;
    let dy = target[1] - oy;
    let d2 = dx * dx + dy * dy;
    if d2 <= range * range {
        let fwd = dx * ax + dy * ay;
        let left = ax * dy - ay * dx;
        // In the view wedge (no trigonometry), with a little slack; the
        // exact test on the bearing follows.
        let in_wedge = fwd * g.sin_half - left.abs() * g.cos_half >= -1e-12 * (1.0 + d2);
        let bearing = if in_wedge {
            left.atan2(fwd)
        } else {
            f64::INFINITY
        };
        if bearing.abs() <= g.half_fov {
            let d = d2.sqrt();
            let sal = (1.0 - d / range) * (1.0 - bearing.abs() / g.half_fov);
            if sal > 0.0 {
                // Any occluder meets the segment to the target, which lies in
                // the cone within range: it is among the candidates.
                let occluded = d > 0.0
                    && scratch.iter().any(|v| {
                        let rect = &bodies[v.index].rect;
                        let (ldx, ldy) = rect.dir_to_local(dx / d, dy / d);
                        cast(rect, v.lx, v.ly, ldx, ldy, d).is_some()
                    });
                if !occluded {
                    best = Some((target_colour, sal));
                    best_sal = sal;
                }
            }
        }
    }

    // Obstacles along each ray; an obstacle must be strictly more salient
    // than the best so far (ties go to the target), i.e. nearer than
    // range * (1 - best / weight) along a ray of angular weight `weight`.
    if !scratch.is_empty() {
        for r in &g.rays {
            if r.weight <= best_sal {
                continue;
            }
            let mut tmin = range * (1.0 - best_sal / r.weight);
            let mut seen = None;
            for v in scratch.iter() {
                let rect = &bodies[v.index].rect;
                let (dx, dy) = rotate(v.lax, v.lay, r);
                if let Some(t) = cast(rect, v.lx, v.ly, dx, dy, tmin)
                    && t < tmin
                {
                    tmin = t;
                    seen = Some(v.index);
                }
            }
            if let Some(i) = seen {
                let sal = (1.0 - tmin / range) * r.weight;
                if sal > best_sal {
                    best_sal = sal;
                    best = Some((bodies[i].colour, sal));
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SensorMount;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The cone culling never drops a rectangle that a dense fan of rays hits.
    #[test]
    fn culling_is_conservative() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let mut kept_and_hit = 0;
        for _ in 0..20_000 {
            let fov = rng.random_range(0.05..std::f64::consts::PI);
            let range = rng.random_range(0.2..4.0);
            let g = SensorGeom::new(
                &SensorMount {
                    x: 0.0,
                    y: 0.0,
                    yaw: 0.0,
                },
                fov,
                range,
                1,
                RayLayout::EdgesIncluded,
            );
            let rect = Rect::new(
                [rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0)],
                [rng.random_range(0.01..0.5), rng.random_range(0.01..0.5)],
                rng.random_range(-3.0..3.0),
            );
            let yaw: f64 = rng.random_range(-3.2..3.2);
            let (ox, oy) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let (ay, ax) = yaw.sin_cos();
            let (lx, ly) = rect.to_local(ox, oy);
            let hit = (0..=400).any(|i| {
                let phi = -0.5 * fov + fov * f64::from(i) / 400.0;
                let (s, c) = (yaw + phi).sin_cos();
                let (dx, dy) = rect.dir_to_local(c, s);
                cast(&rect, lx, ly, dx, dy, range).is_some()
            });
            let kept = g.may_see(ox, oy, ax, ay, &rect);
            if hit {
                assert!(
                    kept,
                    "culled a visible rectangle: {rect:?} from ({ox}, {oy}) yaw {yaw}"
                );
                kept_and_hit += 1;
            }
        }
        assert!(kept_and_hit > 1000, "{kept_and_hit}");
    }

    #[test]
    fn ray_layouts() {
        let m = SensorMount {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
        };
        let g = SensorGeom::new(&m, 1.0, 1.0, 5, RayLayout::EdgesIncluded);
        let angles: Vec<f64> = g.rays.iter().map(|r| r.sin.atan2(r.cos)).collect();
        for (a, e) in angles.iter().zip([-0.5, -0.25, 0.0, 0.25, 0.5]) {
            assert!((a - e).abs() < 1e-12);
        }
        let g = SensorGeom::new(&m, 1.0, 1.0, 1, RayLayout::EdgesIncluded);
        assert_eq!(g.rays[0].sin, 0.0);
        let g = SensorGeom::new(&m, 1.0, 1.0, 4, RayLayout::SectorCentres);
        let angles: Vec<f64> = g.rays.iter().map(|r| r.sin.atan2(r.cos)).collect();
        for (a, e) in angles.iter().zip([-0.375, -0.125, 0.125, 0.375]) {
            assert!((a - e).abs() < 1e-12);
        }
        assert!((g.rays[1].weight - 0.75).abs() < 1e-12);
    }
}
