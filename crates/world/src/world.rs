//! The simulated world: one episode of a differential-drive robot in a walled
//! arena with rectangular obstacles and a target.

use std::f64::consts::{PI, TAU};
use std::fmt;

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::config::WorldConfig;
use crate::error::{CommandError, ConfigError, WorldError};
use crate::geometry::{Bounds, Pose2, Rgba, wrap_angle};
use crate::kinematics::{DiffDrive, WheelSpeeds, arc_step};
use crate::motion::ObstacleMotion;
use crate::noise::Noise;
use crate::scenario::Scenario;
use crate::sensors::{
    ColourReading, LEFT, LocalView, RIGHT, RangeReading, RayLayout, RobotAt, SensorGeom,
    SensorReadings, TargetAt, most_salient, nearest_echo,
};

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The robot centre came within `episode.target_reached_distance` of the target centre.
    Reached,
    /// The footprint touched an obstacle or a wall.
    Collided,
    /// `episode.timeout` elapsed first.
    TimedOut,
}

impl Outcome {
    /// Whether the episode succeeded.
    pub fn is_success(self) -> bool {
        self == Outcome::Reached
    }

    /// The snake_case name (as in JSON): `reached`, `collided`, `timed_out`.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Collided => "collided",
            Outcome::TimedOut => "timed_out",
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What a motion command did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandReport {
    /// Whether the command exceeded `robot.max_wheel_speed` (by more than
    /// round-off) and was scaled down.
    pub clamped: bool,
    /// The wheel speeds now applied (rad/s); zero once the episode has ended.
    pub applied: WheelSpeeds,
}

/// Privileged state, for rewards, logging and evaluation (not a sensor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTruth {
    /// The robot's pose.
    pub pose: Pose2,
    /// Robot centre to target centre, m.
    pub target_distance: f64,
    /// Direction of the target centre in the robot frame, rad in (−π, π], CCW positive (left).
    pub target_bearing: f64,
    /// Smallest distance from the footprint to any obstacle or wall, m; ≤ 0 in contact.
    pub obstacle_clearance: f64,
}

/// Episode statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EpisodeStats {
    /// Distance travelled by the robot centre, m (exact arc lengths summed).
    pub path_length: f64,
    /// Start position to target centre, m.
    pub straight_line_distance: f64,
    /// Episode time, s.
    pub elapsed: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// How the episode ended, if it has.
    pub outcome: Option<Outcome>,
}

/// Every how many steps the incrementally rotated heading vector is
/// recomputed from the heading angle (bounds rounding drift).
const RESYNC_STEPS: u64 = 1024;

/// One episode of the simulated world. Pure, deterministic from the
/// scenario and the noise seed, no allocation in [`World::step`] or
/// [`World::sense`].
///
/// Each [`step`](World::step) advances `physics.dt` on the exact arc of the
/// current wheel speeds (see [`kinematics`](crate::kinematics)), moves the
/// moving obstacles (see [`motion`](crate::motion)), then tests,
/// in this order: contact of the footprint with an obstacle or wall
/// ([`Outcome::Collided`], touching counts), target reached
/// ([`Outcome::Reached`]), timeout ([`Outcome::TimedOut`]). Once an outcome is
/// set the robot is stopped and the world frozen: `step` returns the outcome
/// again without motion, and commands are checked but not applied.
#[derive(Debug, Clone)]
pub struct World {
    cfg: WorldConfig,
    scenario: Scenario,
    drive: DiffDrive,
    bounds: Bounds,
    motion: ObstacleMotion,
    footprint: f64,
    footprint2: f64,
    target: [f64; 2],
    target_colour: Rgba,
    reached2: f64,
    dt: f64,
    timeout_steps: u64,
    max_wheel: f64,
    ultrasonic: [SensorGeom; 2],
    colour: [SensorGeom; 2],
    us_min: f64,
    us_max: f64,
    us_fov: f32,
    noise: Noise,
    scratch: Vec<LocalView>,
    rng: Xoshiro256PlusPlus,

    // State.
    x: f64,
    y: f64,
    theta: f64,
    c: f64,
    s: f64,
    wheels: WheelSpeeds,
    translating: bool,
    /// Distance (m) the robot centre can still travel that certainly brings
    /// neither contact nor the target within reach (it moves at most
    /// `step_len` per step); the exact tests are skipped while it lasts.
    safe_room: f64,
    step_dx: f64,
    step_dy: f64,
    step_c: f64,
    step_s: f64,
    step_dtheta: f64,
    step_len: f64,
    steps: u64,
    path_length: f64,
    outcome: Option<Outcome>,
}

impl World {
    /// A world for one episode. Validates the config and the scenario
    /// ([`Scenario::validate`]); `noise_seed` seeds the sensor-noise generator
    /// (Xoshiro256++), which is only drawn from when noise is configured.
    pub fn new(
        cfg: &WorldConfig,
        scenario: Scenario,
        noise_seed: u64,
    ) -> Result<World, WorldError> {
        cfg.validate()?;
        scenario.validate(cfg)?;
        let u = &cfg.ultrasonic;
        let co = &cfg.colour;
        let fr = cfg.robot.footprint_radius;
        let mut w = World {
            drive: DiffDrive::of(&cfg.robot),
            bounds: Bounds::from(&cfg.arena),
            motion: ObstacleMotion::empty(cfg),
            footprint: fr,
            footprint2: fr * fr,
            target: [0.0; 2],
            target_colour: Rgba::NONE,
            reached2: cfg.episode.target_reached_distance.powi(2),
            dt: cfg.physics.dt,
            timeout_steps: cfg.timeout_steps(),
            max_wheel: cfg.robot.max_wheel_speed,
            ultrasonic: [
                SensorGeom::new(
                    &u.left,
                    u.field_of_view,
                    u.max_range,
                    u.rays,
                    RayLayout::EdgesIncluded,
                ),
                SensorGeom::new(
                    &u.right,
                    u.field_of_view,
                    u.max_range,
                    u.rays,
                    RayLayout::EdgesIncluded,
                ),
            ],
            colour: [
                SensorGeom::new(
                    &co.left,
                    co.field_of_view,
                    co.max_range,
                    co.rays,
                    RayLayout::SectorCentres,
                ),
                SensorGeom::new(
                    &co.right,
                    co.field_of_view,
                    co.max_range,
                    co.rays,
                    RayLayout::SectorCentres,
                ),
            ],
            us_min: u.min_range,
            us_max: u.max_range,
            us_fov: u.field_of_view as f32,
            noise: Noise::of(cfg),
            scratch: Vec::new(),
            rng: Xoshiro256PlusPlus::seed_from_u64(noise_seed),
            x: 0.0,
            y: 0.0,
            theta: 0.0,
            c: 1.0,
            s: 0.0,
            wheels: WheelSpeeds::ZERO,
            translating: false,
            safe_room: 0.0,
            step_dx: 0.0,
            step_dy: 0.0,
            step_c: 1.0,
            step_s: 0.0,
            step_dtheta: 0.0,
            step_len: 0.0,
            steps: 0,
            path_length: 0.0,
            outcome: None,
            cfg: cfg.clone(),
            scenario: scenario.clone(),
        };
        w.load(scenario, noise_seed);
        Ok(w)
    }

    /// Starts a new episode in the same world configuration: validates
    /// `scenario`, resets time, statistics, outcome and wheel speeds, and
    /// reseeds the noise generator. Equivalent to [`World::new`] with this
    /// world's config, reusing its storage. On error the world is unchanged.
    pub fn reset(&mut self, scenario: Scenario, noise_seed: u64) -> Result<(), WorldError> {
        scenario.validate(&self.cfg)?;
        self.load(scenario, noise_seed);
        Ok(())
    }

    fn load(&mut self, scenario: Scenario, noise_seed: u64) {
        self.motion.load(&scenario);
        self.scratch.clear();
        self.scratch.reserve(self.motion.bodies.len());
        self.target = scenario.target.position;
        self.target_colour = scenario.target.colour;
        self.rng = Xoshiro256PlusPlus::seed_from_u64(noise_seed);
        self.x = scenario.start.x;
        self.y = scenario.start.y;
        self.theta = wrap_angle(scenario.start.theta);
        let (s, c) = self.theta.sin_cos();
        self.c = c;
        self.s = s;
        self.steps = 0;
        self.safe_room = 0.0;
        self.path_length = 0.0;
        self.outcome = None;
        self.scenario = scenario;
        self.apply(WheelSpeeds::ZERO);
    }

    /// Applies already-checked wheel speeds (zero once the episode has ended).
    fn apply(&mut self, w: WheelSpeeds) {
        let w = if self.outcome.is_some() {
            WheelSpeeds::ZERO
        } else {
            w
        };
        if w == self.wheels {
            // Invariant: the step constants always match `self.wheels`.
            return;
        }
        self.wheels = w;
        let (v, omega) = self.drive.body_twist(w);
        let (dx, dy, dtheta, sh, ch) = arc_step(v, omega, self.dt);
        self.step_dx = dx;
        self.step_dy = dy;
        self.step_dtheta = dtheta;
        // cos/sin of dtheta from the half angle (accurate for small angles).
        self.step_c = 1.0 - 2.0 * sh * sh;
        self.step_s = 2.0 * sh * ch;
        self.step_len = v.abs() * self.dt;
        self.translating = dx != 0.0 || dy != 0.0;
    }

    /// Sets the wheel angular speeds (rad/s). A NaN or infinite speed is
    /// refused with [`CommandError::NonFinite`] and the robot is stopped. If
    /// either wheel exceeds `robot.max_wheel_speed`, both are scaled by the
    /// same factor so that the faster one runs at the limit: the ratio of
    /// the wheel speeds, and so the curvature of the path, is kept
    /// (`CommandReport::clamped` is then true).
    pub fn set_wheel_speeds(&mut self, w: WheelSpeeds) -> Result<CommandReport, CommandError> {
        for (field, value) in [("left", w.left), ("right", w.right)] {
            if !value.is_finite() {
                self.stop();
                return Err(CommandError::NonFinite { field, value });
            }
        }
        let (w, clamped) = clamp_uniform(w, self.max_wheel);
        self.apply(w);
        Ok(CommandReport {
            clamped,
            applied: self.wheels,
        })
    }

    /// Sets the body twist: `linear` m/s forward, `angular` rad/s CCW (as
    /// `geometry_msgs/Twist` on `cmd_vel`). Converted to wheel speeds with
    /// `robot.wheel_radius` and `robot.axle_length`; then checked and clamped
    /// as in [`World::set_wheel_speeds`]: the uniform scaling keeps the ratio
    /// `linear / angular` (the turning radius) and reduces both.
    pub fn set_twist(&mut self, linear: f64, angular: f64) -> Result<CommandReport, CommandError> {
        for (field, value) in [("linear", linear), ("angular", angular)] {
            if !value.is_finite() {
                self.stop();
                return Err(CommandError::NonFinite { field, value });
            }
        }
        let w = self.drive.wheel_speeds(linear, angular);
        let (w, clamped) = if w.left.is_finite() && w.right.is_finite() {
            clamp_uniform(w, self.max_wheel)
        } else {
            // A huge finite twist overflowed: normalise it first (scaling the
            // twist scales both wheel speeds by the same factor).
            let k = linear.abs().max(angular.abs());
            let n = self.drive.wheel_speeds(linear / k, angular / k);
            let m = n.left.abs().max(n.right.abs());
            let f = self.max_wheel / m;
            let w = WheelSpeeds::new(
                (n.left * f).clamp(-self.max_wheel, self.max_wheel),
                (n.right * f).clamp(-self.max_wheel, self.max_wheel),
            );
            (w, true)
        };
        self.apply(w);
        Ok(CommandReport {
            clamped,
            applied: self.wheels,
        })
    }

    /// Stops both wheels.
    pub fn stop(&mut self) {
        self.apply(WheelSpeeds::ZERO);
    }

    /// Advances one physics step (`physics.dt`) and returns the outcome, if
    /// the episode has ended (now or before).
    #[inline]
    pub fn step(&mut self) -> Option<Outcome> {
        if self.outcome.is_some() {
            return self.outcome;
        }
        let (c, s) = (self.c, self.s);
        if self.translating {
            self.x += c * self.step_dx - s * self.step_dy;
            self.y += s * self.step_dx + c * self.step_dy;
            self.path_length += self.step_len;
        }
        if self.step_dtheta != 0.0 {
            self.c = c * self.step_c - s * self.step_s;
            self.s = s * self.step_c + c * self.step_s;
            let mut t = self.theta + self.step_dtheta;
            if t > PI {
                t -= TAU;
            } else if t <= -PI {
                t += TAU;
            }
            self.theta = t;
        }
        self.steps += 1;
        if self.steps.is_multiple_of(RESYNC_STEPS) {
            let (s, c) = self.theta.sin_cos();
            self.c = c;
            self.s = s;
        }
        // Only motion can change contact or reaching (the start is clear
        // and not reached): the robot's translation, or moving obstacles
        // (which move after the robot, each point at most `max_step`).
        let moved = if self.motion.is_moving() {
            self.motion.step();
            self.safe_room -= self.step_len + self.motion.max_step();
            true
        } else if self.translating {
            self.safe_room -= self.step_len;
            true
        } else {
            false
        };
        if moved && self.safe_room <= 0.0 {
            if self.in_contact() {
                return self.end(Outcome::Collided);
            }
            let dx = self.x - self.target[0];
            let dy = self.y - self.target[1];
            if dx * dx + dy * dy <= self.reached2 {
                return self.end(Outcome::Reached);
            }
            self.safe_room = self.room_to_event();
        }
        if self.steps >= self.timeout_steps {
            return self.end(Outcome::TimedOut);
        }
        None
    }

    fn end(&mut self, o: Outcome) -> Option<Outcome> {
        self.outcome = Some(o);
        self.apply(WheelSpeeds::ZERO);
        self.outcome
    }

    /// How far the robot centre can certainly travel before contact or
    /// reaching the target: the smaller of the footprint clearance and the
    /// distance to the reach circle, less a margin for rounding (0 if none).
    fn room_to_event(&self) -> f64 {
        const MARGIN: f64 = 1e-9; // m, far above accumulated rounding
        let reach = (self.x - self.target[0]).hypot(self.y - self.target[1]) - self.reached2.sqrt();
        let room = self.clearance().min(reach) - MARGIN;
        if room > 0.0 { room } else { 0.0 }
    }

    #[inline]
    fn in_contact(&self) -> bool {
        let (x, y, r) = (self.x, self.y, self.footprint);
        if self.bounds.wall_distance(x, y) <= r {
            return true;
        }
        self.motion.bodies.iter().any(|b| {
            b.rect
                .touches_disc(x, y, r, self.footprint2, b.contact_reach2)
        })
    }

    /// Advances up to `steps` physics steps, stopping early at an outcome.
    pub fn advance(&mut self, steps: u32) -> Option<Outcome> {
        for _ in 0..steps {
            if let Some(o) = self.step() {
                return Some(o);
            }
        }
        self.outcome
    }

    /// Reads all four sensors at the current pose. Gaussian noise, if
    /// configured, comes from the world's own generator, one draw per noisy
    /// sensor per call whatever is seen (so the random stream does not
    /// depend on the scene). Order: ultrasonic left, right, colour left, right.
    pub fn sense(&mut self) -> SensorReadings {
        let ultrasonic = [self.range_reading(LEFT), self.range_reading(RIGHT)];
        let colour = [self.colour_reading(LEFT), self.colour_reading(RIGHT)];
        SensorReadings { ultrasonic, colour }
    }

    fn range_reading(&mut self, k: usize) -> RangeReading {
        let echo = nearest_echo(
            &self.ultrasonic[k],
            &self.bounds,
            &self.motion.bodies,
            &self.robot_at(),
        );
        let range = self.noise.range(&mut self.rng, echo);
        RangeReading {
            range: range as f32,
            min_range: self.us_min as f32,
            max_range: self.us_max as f32,
            field_of_view: self.us_fov,
        }
    }

    fn colour_reading(&mut self, k: usize) -> ColourReading {
        let (robot, target) = (self.robot_at(), self.target_at());
        let seen = most_salient(
            &self.colour[k],
            &self.motion.bodies,
            &target,
            &mut self.scratch,
            &robot,
        );
        self.noise.colour(&mut self.rng, seen)
    }

    /// Whether either colour sensor reports the target now (its most
    /// salient object), noise aside. Draws no noise, so it does not change
    /// the noise sequence of [`World::sense`].
    pub fn target_reported(&mut self) -> bool {
        let (robot, target) = (self.robot_at(), self.target_at());
        (0..2).any(|k| {
            matches!(
                most_salient(
                    &self.colour[k],
                    &self.motion.bodies,
                    &target,
                    &mut self.scratch,
                    &robot,
                ),
                Some((colour, _)) if colour == self.target_colour
            )
        })
    }

    fn robot_at(&self) -> RobotAt {
        RobotAt {
            x: self.x,
            y: self.y,
            c: self.c,
            s: self.s,
        }
    }

    fn target_at(&self) -> TargetAt {
        TargetAt {
            at: self.target,
            colour: self.target_colour,
        }
    }

    /// The robot's pose in the arena frame, heading in (−π, π].
    pub fn pose(&self) -> Pose2 {
        Pose2 {
            x: self.x,
            y: self.y,
            theta: self.theta,
        }
    }

    /// The wheel speeds being applied, rad/s.
    pub fn wheel_speeds(&self) -> WheelSpeeds {
        self.wheels
    }

    /// The body twist of the applied wheel speeds: (v m/s, ω rad/s).
    pub fn body_twist(&self) -> (f64, f64) {
        self.drive.body_twist(self.wheels)
    }

    /// Physics steps taken in this episode.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Episode time, s: `steps * physics.dt` (integer steps, so no drift).
    pub fn elapsed(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// How the episode ended, if it has.
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// Privileged state: distance and bearing to the target, clearance to
    /// the nearest obstacle or wall.
    pub fn ground_truth(&self) -> GroundTruth {
        let dx = self.target[0] - self.x;
        let dy = self.target[1] - self.y;
        let fwd = self.c * dx + self.s * dy;
        let left = -self.s * dx + self.c * dy;
        GroundTruth {
            pose: self.pose(),
            target_distance: dx.hypot(dy),
            target_bearing: wrap_angle(left.atan2(fwd)),
            obstacle_clearance: self.clearance(),
        }
    }

    /// Smallest distance from the footprint to any obstacle or wall (≤ 0 in contact).
    fn clearance(&self) -> f64 {
        let walls = self.bounds.wall_distance(self.x, self.y);
        let nearest = self
            .motion
            .bodies
            .iter()
            .map(|b| b.rect.signed_distance(self.x, self.y))
            .fold(walls, f64::min);
        nearest - self.footprint
    }

    /// Episode statistics so far.
    pub fn stats(&self) -> EpisodeStats {
        EpisodeStats {
            path_length: self.path_length,
            straight_line_distance: self.scenario.start_target_distance(),
            elapsed: self.elapsed(),
            steps: self.steps,
            outcome: self.outcome,
        }
    }

    /// Each obstacle's pose now (centre, yaw), in scenario order; moving
    /// obstacles move every step. Allocates nothing.
    pub fn obstacle_poses(&self) -> impl ExactSizeIterator<Item = Pose2> + '_ {
        self.motion.poses()
    }

    /// The obstacles as they move (poses, velocities, yaw rates).
    pub fn obstacles(&self) -> &ObstacleMotion {
        &self.motion
    }

    /// The scenario of this episode (obstacles at their start poses).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The configuration.
    pub fn config(&self) -> &WorldConfig {
        &self.cfg
    }

    /// Sets `episode.timeout` (s) for the episode in progress and later
    /// ones, as if the world had been configured with it (the experiment's
    /// testing phase may run longer episodes than training). A value the
    /// config would refuse is refused the same way, naming
    /// `episode.timeout`; the world is then unchanged.
    pub fn set_timeout(&mut self, timeout: f64) -> Result<(), ConfigError> {
        let mut cfg = self.cfg.clone();
        cfg.episode.timeout = timeout;
        cfg.validate()?;
        self.timeout_steps = cfg.timeout_steps();
        self.cfg = cfg;
        Ok(())
    }
}

/// How far (relative) a wheel speed may exceed its limit before the clamp
/// is reported: a controller that limits its own twist to the wheels (as
/// the brain does) lands on the limit only up to the round-off of the
/// twist → wheel conversion. The speed is still clamped.
const CLAMP_REPORT_TOLERANCE: f64 = 1e-9;

/// Scales both wheels by one factor so the faster runs at `max`, if it
/// exceeded it; reports it if it exceeded it by more than round-off. Inputs
/// are finite.
fn clamp_uniform(w: WheelSpeeds, max: f64) -> (WheelSpeeds, bool) {
    let m = w.left.abs().max(w.right.abs());
    if m <= max {
        return (w, false);
    }
    let k = max / m;
    (
        WheelSpeeds {
            left: (w.left * k).clamp(-max, max),
            right: (w.right * k).clamp(-max, max),
        },
        m > max * (1.0 + CLAMP_REPORT_TOLERANCE),
    )
}
