//! Scenarios: the obstacles, target and start pose of one episode, generated
//! from a seed or replayed from JSON. The arena size comes from the config.

use std::f64::consts::{FRAC_PI_2, PI};

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::config::{WorldConfig, check_colour};
use crate::error::ScenarioError;
use crate::geometry::{Body, Bounds, Pose2, Rect, Rgba, wrap_angle};

/// A rectangular obstacle at its start pose, static or moving.
///
/// A moving obstacle (non-zero `velocity` or `yaw_rate`) translates and
/// turns at these rates, bouncing as [`motion`](crate::motion) describes.
/// The two motion fields are optional in JSON (`#[serde(default)]`):
/// scenario files written before obstacles could move load as static.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre in the arena frame, m.
    pub center: [f64; 2],
    /// Half side lengths along the obstacle's own x and y axes, m.
    pub half_extents: [f64; 2],
    /// Rotation of the obstacle's axes from the arena's, rad (CCW).
    pub yaw: f64,
    /// Colour seen by the colour sensors.
    pub colour: Rgba,
    /// Velocity of the centre in the arena frame, m/s (absent: `[0, 0]`).
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Yaw rate, rad/s, counter-clockwise (absent: 0).
    #[serde(default)]
    pub yaw_rate: f64,
}

impl Obstacle {
    /// A static obstacle.
    pub fn fixed(center: [f64; 2], half_extents: [f64; 2], yaw: f64, colour: Rgba) -> Self {
        Obstacle {
            center,
            half_extents,
            yaw,
            colour,
            velocity: [0.0, 0.0],
            yaw_rate: 0.0,
        }
    }

    /// Whether the obstacle moves (a non-zero velocity or yaw rate).
    pub fn is_moving(&self) -> bool {
        self.velocity != [0.0, 0.0] || self.yaw_rate != 0.0
    }

    /// The largest distance any point of the obstacle moves in `dt` s
    /// (speed plus yaw rate times the half diagonal), m.
    pub fn max_step(&self, dt: f64) -> f64 {
        let speed = self.velocity[0].hypot(self.velocity[1]);
        let half_diagonal = self.half_extents[0].hypot(self.half_extents[1]);
        (speed + self.yaw_rate.abs() * half_diagonal) * dt
    }

    /// The obstacle's rectangle, frame precomputed.
    pub(crate) fn rect(&self) -> Rect {
        Rect::new(self.center, self.half_extents, self.yaw)
    }

    /// The obstacle as the world uses it, for a robot footprint of radius
    /// `footprint_radius`.
    pub(crate) fn body(&self, footprint_radius: f64) -> Body {
        Body::new(self.rect(), self.colour, footprint_radius)
    }
}

/// The target disc. It is a marker, not a physical object: the robot may
/// drive onto it, ultrasound does not see it and it does not occlude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Centre in the arena frame, m.
    pub position: [f64; 2],
    /// Radius, m.
    pub radius: f64,
    /// Colour seen by the colour sensors.
    pub colour: Rgba,
}

/// One episode's layout. The arena itself is given by the config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The seed it was generated from (`None` for hand-built scenarios).
    pub seed: Option<u64>,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The target.
    pub target: Target,
    /// The robot's start pose.
    pub start: Pose2,
}

/// Scenarios saved and replayed together (one per episode), as one JSON
/// document `{"scenarios": [...]}`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSet {
    /// The scenarios, in episode order.
    pub scenarios: Vec<Scenario>,
}

/// Uniform in [lo, hi) (or `lo` when the interval is empty); never panics.
fn uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    let u: f64 = rng.random();
    lo + (hi - lo) * u
}

fn json_error(e: serde_json::Error) -> ScenarioError {
    ScenarioError::Json {
        source: std::sync::Arc::new(e),
    }
}

fn to_pretty_json<T: Serialize>(v: &T) -> String {
    // Serialising these plain structs cannot fail (no maps, no custom
    // serialisers); non-finite floats become `null`, which `from_json` refuses.
    serde_json::to_string_pretty(v).unwrap_or_default()
}

/// Step 4 of [`Scenario::generate`]: each obstacle's velocity and yaw rate.
fn draw_motion(cfg: &WorldConfig, seed: u64, obstacles: &mut [Obstacle]) {
    let oc = &cfg.obstacles;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    rng.jump();
    for o in obstacles {
        let direction = uniform(&mut rng, -PI, PI);
        let yaw_rate = uniform(&mut rng, -oc.yaw_rate, oc.yaw_rate);
        if oc.speed > 0.0 {
            let (s, c) = direction.sin_cos();
            o.velocity = [oc.speed * c, oc.speed * s];
        }
        if oc.yaw_rate > 0.0 {
            o.yaw_rate = yaw_rate;
        }
    }
}

impl Scenario {
    /// Whether any obstacle moves.
    pub fn has_moving_obstacles(&self) -> bool {
        self.obstacles.iter().any(Obstacle::is_moving)
    }

    /// Draws a scenario from `seed` (Xoshiro256++ seeded with `seed_from_u64`):
    ///
    /// 1. `obstacles.count` rectangles, sides uniform in
    ///    [`min_side`, `max_side`], yaw uniform in [−π/2, π/2) if
    ///    `random_yaw` (else 0), centre uniform such that the rectangle is at
    ///    least `wall_margin` from every wall, kept if at least `min_gap` from
    ///    every obstacle placed before (non-overlapping);
    /// 2. the target, centre uniform such that its disc is at least
    ///    `target.clearance` from every wall and obstacle;
    /// 3. the start pose, position uniform such that the footprint is at least
    ///    `episode.start_clearance` from every wall and obstacle and the centre
    ///    at least `episode.min_start_target_distance` from the target's;
    ///    heading uniform in (−π, π];
    /// 4. only if `obstacles.speed` or `obstacles.yaw_rate` is non-zero,
    ///    each obstacle's motion, from a second stream (the same generator
    ///    after one Xoshiro256++ `jump()`, 2^128 draws ahead, so it never
    ///    meets the first): a direction uniform in [−π, π) and a yaw rate
    ///    uniform in [−yaw_rate, yaw_rate], both drawn for every obstacle
    ///    (velocity `speed · (cos, sin)` of the direction). Steps 1–3 draw
    ///    the same numbers whatever the motion settings, so a moving
    ///    scenario has the static one's layout.
    ///
    /// Each object gets `episode.placement_attempts` tries; when they run out
    /// the result is [`ScenarioError::CannotPlace`] naming the object.
    pub fn generate(cfg: &WorldConfig, seed: u64) -> Result<Scenario, ScenarioError> {
        cfg.validate()?;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let b = Bounds::from(&cfg.arena);
        let oc = &cfg.obstacles;
        let attempts = cfg.episode.placement_attempts;
        let count = oc.count as usize;

        let mut rects: Vec<Rect> = Vec::with_capacity(count);
        let mut obstacles = Vec::with_capacity(count);
        for i in 0..count {
            let mut placed = false;
            for _ in 0..attempts {
                let hx = 0.5 * uniform(&mut rng, oc.min_side, oc.max_side);
                let hy = 0.5 * uniform(&mut rng, oc.min_side, oc.max_side);
                let yaw = if oc.random_yaw {
                    uniform(&mut rng, -FRAC_PI_2, FRAC_PI_2)
                } else {
                    0.0
                };
                let probe = Rect::new([0.0, 0.0], [hx, hy], yaw);
                let (ex, ey) = probe.aabb_half_extents();
                let lim_x = b.hx - oc.wall_margin - ex;
                let lim_y = b.hy - oc.wall_margin - ey;
                // Draw the centre even when it cannot fit, so that the random
                // stream does not depend on which branch was taken.
                let cx = uniform(&mut rng, -lim_x, lim_x);
                let cy = uniform(&mut rng, -lim_y, lim_y);
                if lim_x < 0.0 || lim_y < 0.0 {
                    continue;
                }
                let rect = Rect::new([cx, cy], [hx, hy], yaw);
                if !rect.inside(&b, oc.wall_margin) {
                    continue;
                }
                if rects.iter().all(|r| r.gap_at_least(&rect, oc.min_gap)) {
                    rects.push(rect);
                    obstacles.push(Obstacle::fixed([cx, cy], [hx, hy], yaw, oc.colour));
                    placed = true;
                    break;
                }
            }
            if !placed {
                return Err(ScenarioError::CannotPlace {
                    what: format!("obstacle {} of {}", i + 1, count),
                    attempts,
                });
            }
        }

        let tc = &cfg.target;
        let t_reach = tc.radius + tc.clearance;
        let mut target = None;
        for _ in 0..attempts {
            let x = uniform(&mut rng, -(b.hx - t_reach), b.hx - t_reach);
            let y = uniform(&mut rng, -(b.hy - t_reach), b.hy - t_reach);
            if rects.iter().all(|r| {
                let d = r.signed_distance(x, y);
                d >= t_reach && d > tc.radius
            }) {
                target = Some(Target {
                    position: [x, y],
                    radius: tc.radius,
                    colour: tc.colour,
                });
                break;
            }
        }
        let Some(target) = target else {
            return Err(ScenarioError::CannotPlace {
                what: "target".into(),
                attempts,
            });
        };

        let ec = &cfg.episode;
        let s_reach = cfg.robot.footprint_radius + ec.start_clearance;
        let min_d2 = ec.min_start_target_distance * ec.min_start_target_distance;
        let [tx, ty] = target.position;
        let mut start = None;
        for _ in 0..attempts {
            let x = uniform(&mut rng, -(b.hx - s_reach), b.hx - s_reach);
            let y = uniform(&mut rng, -(b.hy - s_reach), b.hy - s_reach);
            let theta = wrap_angle(uniform(&mut rng, -PI, PI));
            let far = (x - tx).powi(2) + (y - ty).powi(2) >= min_d2;
            // Strictly clear even with a zero start_clearance (touching is contact).
            let fr = cfg.robot.footprint_radius;
            let clear = b.wall_distance(x, y) > fr
                && rects.iter().all(|r| {
                    let d = r.signed_distance(x, y);
                    d >= s_reach && d > fr
                });
            if far && clear {
                start = Some(Pose2 { x, y, theta });
                break;
            }
        }
        let Some(start) = start else {
            return Err(ScenarioError::CannotPlace {
                what: "start pose".into(),
                attempts,
            });
        };

        if oc.speed > 0.0 || oc.yaw_rate > 0.0 {
            draw_motion(cfg, seed, &mut obstacles);
        }

        Ok(Scenario {
            seed: Some(seed),
            obstacles,
            target,
            start,
        })
    }

    /// Checks that a (replayed or hand-built) scenario is physically
    /// consistent with `cfg`: every number finite, obstacles with positive
    /// sizes inside the arena, colours valid, the target disc inside the arena
    /// and not touching any obstacle, the start footprint touching nothing,
    /// and the start not already within `episode.target_reached_distance`.
    ///
    /// A moving obstacle must also be finite in its motion, move less than
    /// `robot.footprint_radius` per physics step, start outside the target's
    /// clearance disc (`target.radius + target.clearance` from its centre,
    /// with this scenario's radius) and touch no other obstacle: the
    /// invariants [`motion`](crate::motion) keeps.
    ///
    /// It does not re-check the generator's statistics (count, side range,
    /// gaps and clearances), so hand-built test scenes are accepted.
    pub fn validate(&self, cfg: &WorldConfig) -> Result<(), ScenarioError> {
        cfg.validate()?;
        self.validate_at("scenario", cfg)
    }

    fn validate_at(&self, path: &str, cfg: &WorldConfig) -> Result<(), ScenarioError> {
        let b = Bounds::from(&cfg.arena);
        let walls = format!("walls at x = +-{}, y = +-{}", b.hx, b.hy);
        let mut rects = Vec::with_capacity(self.obstacles.len());
        for (i, o) in self.obstacles.iter().enumerate() {
            let p = format!("{path}.obstacles[{i}]");
            for (k, v) in o.center.iter().enumerate() {
                if !v.is_finite() {
                    return Err(ScenarioError::invalid(
                        format!("{p}.center[{k}]"),
                        format!("must be finite, got {v}"),
                    ));
                }
            }
            for (k, v) in o.half_extents.iter().enumerate() {
                if !(v.is_finite() && *v > 0.0) {
                    return Err(ScenarioError::invalid(
                        format!("{p}.half_extents[{k}]"),
                        format!("must be > 0, got {v}"),
                    ));
                }
            }
            if !o.yaw.is_finite() {
                return Err(ScenarioError::invalid(
                    format!("{p}.yaw"),
                    format!("must be finite, got {}", o.yaw),
                ));
            }
            check_colour(&format!("{p}.colour"), &o.colour)
                .map_err(|(f, m)| ScenarioError::invalid(f, m))?;
            for (k, v) in o.velocity.iter().enumerate() {
                if !v.is_finite() {
                    return Err(ScenarioError::invalid(
                        format!("{p}.velocity[{k}]"),
                        format!("must be finite, got {v}"),
                    ));
                }
            }
            if !o.yaw_rate.is_finite() {
                return Err(ScenarioError::invalid(
                    format!("{p}.yaw_rate"),
                    format!("must be finite, got {}", o.yaw_rate),
                ));
            }
            let step = o.max_step(cfg.physics.dt);
            if !(step < cfg.robot.footprint_radius) {
                return Err(ScenarioError::invalid(
                    format!("{p}.velocity"),
                    format!(
                        "with yaw_rate {} rad/s moves a point of the obstacle {step} m in one physics step, \
                         which must be < robot.footprint_radius ({} m); got {:?} m/s",
                        o.yaw_rate, cfg.robot.footprint_radius, o.velocity
                    ),
                ));
            }
            let r = o.rect();
            if !r.inside(&b, 0.0) {
                return Err(ScenarioError::invalid(
                    p,
                    format!(
                        "must lie inside the arena ({walls}), got center {:?}, half_extents {:?}, yaw {}",
                        o.center, o.half_extents, o.yaw
                    ),
                ));
            }
            rects.push(r);
        }

        let t = &self.target;
        let p = format!("{path}.target");
        for (k, v) in t.position.iter().enumerate() {
            if !v.is_finite() {
                return Err(ScenarioError::invalid(
                    format!("{p}.position[{k}]"),
                    format!("must be finite, got {v}"),
                ));
            }
        }
        if !(t.radius.is_finite() && t.radius > 0.0) {
            return Err(ScenarioError::invalid(
                format!("{p}.radius"),
                format!("must be > 0, got {}", t.radius),
            ));
        }
        check_colour(&format!("{p}.colour"), &t.colour)
            .map_err(|(f, m)| ScenarioError::invalid(f, m))?;
        let [tx, ty] = t.position;
        if !(b.wall_distance(tx, ty) >= t.radius) {
            return Err(ScenarioError::invalid(
                p,
                format!(
                    "disc must lie inside the arena ({walls}), got position {:?}, radius {}",
                    t.position, t.radius
                ),
            ));
        }
        let keep_out = t.radius + cfg.target.clearance;
        for (i, (r, o)) in rects.iter().zip(&self.obstacles).enumerate() {
            let d = r.signed_distance(tx, ty);
            if o.is_moving() && !(d >= keep_out) {
                return Err(ScenarioError::invalid(
                    format!("{path}.obstacles[{i}]"),
                    format!(
                        "moves, so it must start outside the target's clearance disc (target.radius + target.clearance = {keep_out} m from {p}'s centre), got {d} m"
                    ),
                ));
            }
            if o.is_moving()
                && let Some(j) =
                    (0..rects.len()).find(|&j| j != i && !r.gap_at_least(&rects[j], 0.0))
            {
                return Err(ScenarioError::invalid(
                    format!("{path}.obstacles[{i}]"),
                    format!("moves, so it must not start touching {path}.obstacles[{j}]"),
                ));
            }
            if !(d > t.radius) {
                return Err(ScenarioError::invalid(
                    p,
                    format!(
                        "must not touch {path}.obstacles[{i}]: its centre is {d} m from it, radius {}",
                        t.radius
                    ),
                ));
            }
        }

        let s = &self.start;
        let p = format!("{path}.start");
        for (name, v) in [("x", s.x), ("y", s.y), ("theta", s.theta)] {
            if !v.is_finite() {
                return Err(ScenarioError::invalid(
                    format!("{p}.{name}"),
                    format!("must be finite, got {v}"),
                ));
            }
        }
        let fr = cfg.robot.footprint_radius;
        let wd = b.wall_distance(s.x, s.y);
        if !(wd > fr) {
            return Err(ScenarioError::invalid(
                p,
                format!(
                    "footprint (radius {fr} m) must not touch the walls ({walls}), got x = {}, y = {}",
                    s.x, s.y
                ),
            ));
        }
        for (i, r) in rects.iter().enumerate() {
            let d = r.signed_distance(s.x, s.y);
            if !(d > fr) {
                return Err(ScenarioError::invalid(
                    p,
                    format!(
                        "footprint (radius {fr} m) must not touch {path}.obstacles[{i}]: its centre is {d} m from it"
                    ),
                ));
            }
        }
        let d = (s.x - tx).hypot(s.y - ty);
        let reach = cfg.episode.target_reached_distance;
        if !(d > reach) {
            return Err(ScenarioError::invalid(
                p,
                format!(
                    "must be farther from the target than episode.target_reached_distance ({reach} m), got {d} m"
                ),
            ));
        }
        Ok(())
    }

    /// Distance from the start position to the target centre, m.
    pub fn start_target_distance(&self) -> f64 {
        (self.start.x - self.target.position[0]).hypot(self.start.y - self.target.position[1])
    }

    /// The scenario as pretty-printed JSON. Floats are written exactly
    /// (shortest round-trip form), so [`Scenario::from_json`] restores it
    /// bit for bit. Non-finite numbers, which [`Scenario::validate`] refuses,
    /// are written as `null`.
    pub fn to_json(&self) -> String {
        to_pretty_json(self)
    }

    /// Parses a scenario written by [`Scenario::to_json`]. Unknown fields are
    /// refused. The result is not checked against a config: call
    /// [`Scenario::validate`] (or [`World::new`](crate::World::new)).
    pub fn from_json(s: &str) -> Result<Scenario, ScenarioError> {
        serde_json::from_str(s).map_err(json_error)
    }
}

impl ScenarioSet {
    /// `count` scenarios from the seeds `first_seed`, `first_seed + 1`, ...
    /// (wrapping).
    pub fn generate(
        cfg: &WorldConfig,
        first_seed: u64,
        count: usize,
    ) -> Result<ScenarioSet, ScenarioError> {
        let mut scenarios = Vec::new();
        for i in 0..count as u64 {
            scenarios.push(Scenario::generate(cfg, first_seed.wrapping_add(i))?);
        }
        Ok(ScenarioSet { scenarios })
    }

    /// Validates every scenario (see [`Scenario::validate`]); errors name the
    /// scenario as `scenarios[i]`.
    pub fn validate(&self, cfg: &WorldConfig) -> Result<(), ScenarioError> {
        cfg.validate()?;
        for (i, s) in self.scenarios.iter().enumerate() {
            s.validate_at(&format!("scenarios[{i}]"), cfg)?;
        }
        Ok(())
    }

    /// The set as pretty-printed JSON (see [`Scenario::to_json`]).
    pub fn to_json(&self) -> String {
        to_pretty_json(self)
    }

    /// Parses a set written by [`ScenarioSet::to_json`]; unknown fields are refused.
    pub fn from_json(s: &str) -> Result<ScenarioSet, ScenarioError> {
        serde_json::from_str(s).map_err(json_error)
    }
}
