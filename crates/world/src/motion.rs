//! Moving obstacles: translation, rotation and bouncing, one physics step at
//! a time.
//!
//! An obstacle moves when its [`Obstacle`](crate::Obstacle) has a non-zero
//! `velocity` or `yaw_rate` (drawn by [`Scenario::generate`] from
//! `obstacles.speed` and `obstacles.yaw_rate`). The robot does not push
//! obstacles: one that runs into the robot ends the episode as
//! [`Outcome::Collided`](crate::Outcome::Collided), as the robot running into
//! it does. The target stays where it is.
//!
//! # The step and the bounce rule
//!
//! Each physics step the moving obstacles are updated one after the other in
//! index order (each sees the others where they are now, the earlier ones
//! already moved this step). For each:
//!
//! 1. **Turn**: the obstacle rotated by `yaw_rate · dt` about its centre is
//!    tried; if it is *clear* (below) it is taken, otherwise the yaw rate is
//!    reversed and the obstacle does not turn this step.
//! 2. **Translate**: the obstacle moved by `velocity · dt` is tried; if it is
//!    clear it is taken. Otherwise the obstacle stays this step and its
//!    velocity bounces off what the tried pose would have touched:
//!    - a wall: the velocity component toward that wall is reversed
//!      (mirror reflection; both components in a corner);
//!    - another obstacle or the target's clearance disc: the velocity is
//!      mirrored about the line through the two centres (the obstacle's
//!      and the other obstacle's, or the target's), if it points toward it;
//!    - if none of these changed the velocity (a rectangle sliding along
//!      another, say), it is reversed, so that no obstacle stays stuck.
//!
//! A pose is **clear** when the rectangle lies inside the arena (touching a
//! wall is allowed), keeps a distance > 0 from every other obstacle, and
//! keeps its points at least `target.radius + target.clearance` from the
//! target's centre. Since a pose is only ever taken when clear, and the
//! scenario starts clear ([`Scenario::validate`] checks it for moving
//! obstacles), obstacles never overlap, never leave the arena and never
//! enter the target's clearance disc. That disc is larger than the robot's
//! footprint (the config requires `target.radius + target.clearance >
//! robot.footprint_radius`), so a robot centred on the target is out of
//! every obstacle's reach: the target stays reachable (the way to it may be
//! blocked for a while, as by any moving obstacle). Bounces keep the speed
//! (up to rounding).
//!
//! Everything is deterministic (plain f64 arithmetic in a fixed order) and
//! [`ObstacleMotion::step`] does not allocate.

use crate::config::WorldConfig;
use crate::error::WorldError;
use crate::geometry::{Body, Bounds, Pose2, Rect, wrap_angle};
use crate::scenario::Scenario;

/// One obstacle's motion state.
#[derive(Debug, Clone, Copy)]
struct State {
    yaw: f64,
    vx: f64,
    vy: f64,
    omega: f64,
    moving: bool,
}

/// The obstacles of one episode as they move: their shapes where they are
/// now, their velocities and yaw rates.
///
/// The [`World`](crate::World) holds one and steps it with the robot; it can
/// also be run alone (no robot: nothing ends it) to replay where a
/// scenario's obstacles went, for figures:
///
/// ```
/// # fn demo(cfg: &snn_nav_world::WorldConfig) -> Result<(), Box<dyn std::error::Error>> {
/// use snn_nav_world::{ObstacleMotion, Scenario};
/// let mut m = ObstacleMotion::new(cfg, &Scenario::generate(cfg, 42)?)?;
/// for _ in 0..1000 {
///     m.step();
/// }
/// let poses: Vec<_> = m.poses().collect(); // after 1000 physics steps
/// # let _ = poses; Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct ObstacleMotion {
    pub(crate) bodies: Vec<Body>,
    state: Vec<State>,
    bounds: Bounds,
    target: [f64; 2],
    keep_out: f64,
    dt: f64,
    clearance: f64,
    footprint: f64,
    moving: bool,
    max_step: f64,
}

impl ObstacleMotion {
    /// The obstacles of `scenario` at their start poses. Validates the
    /// config and the scenario ([`Scenario::validate`]).
    pub fn new(cfg: &WorldConfig, scenario: &Scenario) -> Result<Self, WorldError> {
        cfg.validate()?;
        scenario.validate(cfg)?;
        let mut m = Self::empty(cfg);
        m.load(scenario);
        Ok(m)
    }

    /// No obstacles, for `cfg` (validated by the caller).
    pub(crate) fn empty(cfg: &WorldConfig) -> Self {
        ObstacleMotion {
            bodies: Vec::new(),
            state: Vec::new(),
            bounds: Bounds::from(&cfg.arena),
            target: [0.0; 2],
            keep_out: 0.0,
            dt: cfg.physics.dt,
            clearance: cfg.target.clearance,
            footprint: cfg.robot.footprint_radius,
            moving: false,
            max_step: 0.0,
        }
    }

    /// Resets to `scenario`'s obstacles at their start poses (validated by
    /// the caller), reusing the storage.
    pub(crate) fn load(&mut self, scenario: &Scenario) {
        let fr = self.footprint;
        self.bodies.clear();
        self.bodies
            .extend(scenario.obstacles.iter().map(|o| o.body(fr)));
        self.state.clear();
        self.state.extend(scenario.obstacles.iter().map(|o| State {
            yaw: o.yaw,
            vx: o.velocity[0],
            vy: o.velocity[1],
            omega: o.yaw_rate,
            moving: o.is_moving(),
        }));
        self.target = scenario.target.position;
        self.keep_out = scenario.target.radius + self.clearance;
        self.moving = scenario.has_moving_obstacles();
        // A bound on how far any point of any obstacle moves per step. Bounces
        // keep the speed up to rounding; the factor covers that.
        self.max_step = scenario
            .obstacles
            .iter()
            .map(|o| o.max_step(self.dt))
            .fold(0.0, f64::max)
            * (1.0 + 1e-6);
    }

    /// Whether any obstacle moves.
    pub fn is_moving(&self) -> bool {
        self.moving
    }

    /// The largest distance a point of an obstacle may move in one step, m.
    pub(crate) fn max_step(&self) -> f64 {
        self.max_step
    }

    /// Each obstacle's pose now, in scenario order: centre (m) and yaw (rad;
    /// a moving obstacle's in (−π, π]). Allocates nothing.
    pub fn poses(&self) -> impl ExactSizeIterator<Item = Pose2> + '_ {
        self.bodies.iter().zip(&self.state).map(|(b, s)| Pose2 {
            x: b.rect.cx,
            y: b.rect.cy,
            theta: s.yaw,
        })
    }

    /// Each obstacle's velocity now (m/s) and yaw rate (rad/s), in scenario
    /// order: bounces change them.
    pub fn velocities(&self) -> impl ExactSizeIterator<Item = ([f64; 2], f64)> + '_ {
        self.state.iter().map(|s| ([s.vx, s.vy], s.omega))
    }

    /// Advances every moving obstacle by one physics step (see the module
    /// documentation for the rule).
    pub fn step(&mut self) {
        if !self.moving {
            return;
        }
        for i in 0..self.state.len() {
            let st = self.state[i];
            if !st.moving {
                continue;
            }
            if st.omega != 0.0 {
                let yaw = wrap_angle(st.yaw + st.omega * self.dt);
                let r = &self.bodies[i].rect;
                let tried = Rect::new([r.cx, r.cy], [r.hx, r.hy], yaw);
                if self.clear(i, &tried) {
                    self.bodies[i].rect = tried;
                    self.state[i].yaw = yaw;
                } else {
                    self.state[i].omega = -st.omega;
                }
            }
            if st.vx != 0.0 || st.vy != 0.0 {
                let mut tried = self.bodies[i].rect.clone();
                tried.cx += st.vx * self.dt;
                tried.cy += st.vy * self.dt;
                if self.clear(i, &tried) {
                    self.bodies[i].rect = tried;
                } else {
                    let (vx, vy) = self.bounce(i, &tried, st.vx, st.vy);
                    self.state[i].vx = vx;
                    self.state[i].vy = vy;
                }
            }
        }
    }

    /// Whether obstacle `i` may take the pose `r`.
    fn clear(&self, i: usize, r: &Rect) -> bool {
        r.inside(&self.bounds, 0.0)
            && r.signed_distance(self.target[0], self.target[1]) >= self.keep_out
            && self
                .bodies
                .iter()
                .enumerate()
                .all(|(j, b)| j == i || r.gap_at_least(&b.rect, 0.0))
    }

    /// The velocity of obstacle `i` after bouncing off what the tried pose
    /// `tried` touches.
    fn bounce(&self, i: usize, tried: &Rect, mut vx: f64, mut vy: f64) -> (f64, f64) {
        let (v0x, v0y) = (vx, vy);
        let b = &self.bounds;
        let (ex, ey) = tried.aabb_half_extents();
        if (tried.cx + ex > b.hx && vx > 0.0) || (tried.cx - ex < -b.hx && vx < 0.0) {
            vx = -vx;
        }
        if (tried.cy + ey > b.hy && vy > 0.0) || (tried.cy - ey < -b.hy && vy < 0.0) {
            vy = -vy;
        }
        let here = &self.bodies[i].rect;
        let [tx, ty] = self.target;
        if tried.signed_distance(tx, ty) < self.keep_out {
            (vx, vy) = mirror(vx, vy, here.cx - tx, here.cy - ty);
        }
        for (j, other) in self.bodies.iter().enumerate() {
            if j != i && !tried.gap_at_least(&other.rect, 0.0) {
                let o = &other.rect;
                (vx, vy) = mirror(vx, vy, here.cx - o.cx, here.cy - o.cy);
            }
        }
        if (vx, vy) == (v0x, v0y) {
            (-vx, -vy)
        } else {
            (vx, vy)
        }
    }
}

/// `(vx, vy)` mirrored about the line along `(nx, ny)` (from the other body
/// toward this one) if it points against it; unchanged otherwise.
fn mirror(vx: f64, vy: f64, nx: f64, ny: f64) -> (f64, f64) {
    let n2 = nx * nx + ny * ny;
    let dot = vx * nx + vy * ny;
    if !(n2 > 0.0) || dot >= 0.0 {
        return (vx, vy);
    }
    let k = 2.0 * dot / n2;
    (vx - k * nx, vy - k * ny)
}

#[cfg(test)]
mod tests {
    use super::mirror;

    #[test]
    fn mirror_reflects_only_approaching_velocities() {
        // Head-on along x: reversed.
        assert_eq!(mirror(-1.0, 0.0, 1.0, 0.0), (1.0, 0.0));
        // Receding: unchanged.
        assert_eq!(mirror(1.0, 0.5, 1.0, 0.0), (1.0, 0.5));
        // Oblique: the normal component flips, the tangential stays.
        let (x, y) = mirror(-0.6, 0.8, 2.0, 0.0);
        assert!((x - 0.6).abs() < 1e-15 && (y - 0.8).abs() < 1e-15);
        // Speed is kept.
        let (x, y) = mirror(-0.3, -0.4, 1.0, 1.0);
        assert!((x.hypot(y) - 0.5).abs() < 1e-15);
    }
}
