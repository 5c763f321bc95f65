//! The world's configuration: every physical number of the simulation.
//!
//! The values live in `config/simulator.yaml` (ROS 2 parameter-file format,
//! under `simulator.ros__parameters.world`); nothing here has a default.
//! All units are SI (m, s, rad, rad/s); angles in the robot frame follow
//! REP-103 (x forward, y left, yaw counter-clockwise).

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::geometry::{Bounds, Rgba};

/// Largest accepted `obstacles.count` (bounds generation time and memory).
pub const MAX_OBSTACLES: u32 = 1000;
/// Largest accepted ray count per sensor (`ultrasonic.rays`, `colour.rays`).
pub const MAX_RAYS: u32 = 1024;
/// Largest accepted `episode.placement_attempts`.
pub const MAX_PLACEMENT_ATTEMPTS: u32 = 1_000_000;
/// Largest accepted episode length in physics steps (`episode.timeout / physics.dt`).
pub const MAX_EPISODE_STEPS: f64 = 1e12;

/// The complete world configuration (`world:` in `config/simulator.yaml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldConfig {
    /// The walled arena.
    pub arena: ArenaConfig,
    /// The differential-drive robot.
    pub robot: RobotConfig,
    /// The two ultrasonic range sensors.
    pub ultrasonic: UltrasonicConfig,
    /// The two colour sensors.
    pub colour: ColourConfig,
    /// Random rectangular obstacles.
    pub obstacles: ObstaclesConfig,
    /// The target disc.
    pub target: TargetConfig,
    /// Episode termination and start placement.
    pub episode: EpisodeConfig,
    /// Integration step.
    pub physics: PhysicsConfig,
}

/// A rectangular arena enclosed by walls. The arena (= `odom`) frame has its
/// origin at the arena's **centre**, x along `size_x`, y along `size_y`: the
/// walls are at x = ±size_x/2 and y = ±size_y/2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArenaConfig {
    /// Inner extent along x, m.
    pub size_x: f64,
    /// Inner extent along y, m.
    pub size_y: f64,
}

impl From<&ArenaConfig> for Bounds {
    fn from(a: &ArenaConfig) -> Self {
        Bounds::new(a.size_x, a.size_y)
    }
}

/// A differential-drive robot with a circular footprint centred on the
/// midpoint of the wheel axle (the `base_link` origin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Wheel radius, m.
    pub wheel_radius: f64,
    /// Distance between the two wheels' contact points, m.
    pub axle_length: f64,
    /// Radius of the circular collision footprint, m.
    pub footprint_radius: f64,
    /// Largest wheel angular speed, rad/s (either direction).
    pub max_wheel_speed: f64,
}

/// Where a sensor sits on the robot, in `base_link` (REP-103).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorMount {
    /// Forward offset, m.
    pub x: f64,
    /// Leftward offset, m.
    pub y: f64,
    /// Heading of the sensor axis, rad, counter-clockwise from robot forward.
    pub yaw: f64,
}

/// Two ultrasonic range sensors (HC-SR04-like).
///
/// The beam cone (full angle `field_of_view`) is sampled by `rays` rays spread
/// evenly from −fov/2 to +fov/2, edges included (one ray: on the axis). The
/// reading is the nearest hit among obstacles and walls (the target is not a
/// physical object and does not echo).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UltrasonicConfig {
    /// Mount of the left sensor (index [`LEFT`](crate::LEFT)).
    pub left: SensorMount,
    /// Mount of the right sensor (index [`RIGHT`](crate::RIGHT)).
    pub right: SensorMount,
    /// Closest measurable range, m; nearer echoes read `-inf` (REP-117).
    pub min_range: f64,
    /// Farthest measurable range, m; nothing within it reads `+inf` (REP-117).
    pub max_range: f64,
    /// Full cone angle, rad (`sensor_msgs/Range.field_of_view`).
    pub field_of_view: f64,
    /// Number of rays sampling the cone.
    pub rays: u32,
    /// Constant part of the standard deviation of the additive Gaussian
    /// range noise, m (0 and `noise_fraction` 0: exact). See
    /// [`RangeReading`](crate::RangeReading) for the noise model.
    pub noise_std: f64,
    /// Part of the range-noise standard deviation proportional to the true
    /// range, 1: the std is `noise_std + noise_fraction * range` (an
    /// uncompensated speed of sound scales every reading; 0: none).
    pub noise_fraction: f64,
    /// Probability that a reading is a missed echo, which reads `+inf`
    /// (REP-117: nothing in range), in [0, 1] (0: never).
    pub miss_probability: f64,
}

/// Two colour sensors.
///
/// Each sees the target and the obstacles within `max_range` and its field of
/// view; obstacles occlude. Walls have no colour and are not reported. See
/// [`ColourReading`](crate::ColourReading) for the intensity formula.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColourConfig {
    /// Mount of the left sensor (index [`LEFT`](crate::LEFT)).
    pub left: SensorMount,
    /// Mount of the right sensor (index [`RIGHT`](crate::RIGHT)).
    pub right: SensorMount,
    /// Farthest visible distance, m.
    pub max_range: f64,
    /// Full horizontal field of view, rad.
    pub field_of_view: f64,
    /// Number of rays sampling the view for obstacles, each at the centre of
    /// one of `rays` equal sectors.
    pub rays: u32,
    /// Standard deviation of additive Gaussian intensity noise (0 = exact);
    /// the noisy intensity is clipped to [0, 1].
    pub intensity_noise_std: f64,
    /// Probability that a reading loses its detection and reports nothing
    /// seen ([`ColourReading::NONE`](crate::ColourReading::NONE): colour
    /// `a = 0`, intensity 0), in [0, 1] (0: never).
    pub miss_probability: f64,
}

/// Random rectangular obstacles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstaclesConfig {
    /// Number of obstacles per scenario.
    pub count: u32,
    /// Smallest side length, m.
    pub min_side: f64,
    /// Largest side length, m (each side drawn uniformly in [min_side, max_side]).
    pub max_side: f64,
    /// Draw each obstacle's yaw uniformly in [−π/2, π/2) (otherwise axis-aligned).
    pub random_yaw: bool,
    /// Smallest distance between two obstacles, m.
    pub min_gap: f64,
    /// Smallest distance between an obstacle and a wall, m.
    pub wall_margin: f64,
    /// Colour of every generated obstacle.
    pub colour: Rgba,
    /// Speed of every generated obstacle, m/s (0: static). Its direction is
    /// drawn uniformly from a stream derived from the scenario seed (see
    /// [`Scenario::generate`](crate::Scenario::generate)); obstacles bounce
    /// off the walls, each other and the target's clearance disc (see
    /// [`motion`](crate::motion)).
    pub speed: f64,
    /// Largest yaw rate of a generated obstacle, rad/s: each one's is drawn
    /// uniformly in [−yaw_rate, yaw_rate] (0: none turns).
    pub yaw_rate: f64,
}

/// The target disc (not a physical object: the robot may drive onto it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetConfig {
    /// Disc radius, m.
    pub radius: f64,
    /// Smallest distance from the disc's edge to any obstacle or wall, m.
    pub clearance: f64,
    /// Colour of the target.
    pub colour: Rgba,
}

/// Episode termination and start placement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeConfig {
    /// Robot centre to target centre distance that counts as reached, m.
    pub target_reached_distance: f64,
    /// Episode length after which it ends as timed out, s.
    pub timeout: f64,
    /// Smallest start-to-target distance of a generated scenario, m.
    pub min_start_target_distance: f64,
    /// Smallest distance from the start footprint to any obstacle or wall, m.
    pub start_clearance: f64,
    /// Random tries to place each obstacle, the target and the start pose
    /// before giving up with [`ScenarioError::CannotPlace`](crate::ScenarioError::CannotPlace).
    pub placement_attempts: u32,
}

/// Integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicsConfig {
    /// Physics step, s.
    pub dt: f64,
}

fn fmt_f(v: f64) -> String {
    format!("{v}")
}

fn finite(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            field,
            format!("must be finite, got {}", fmt_f(v)),
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            field,
            format!("must be > 0, got {}", fmt_f(v)),
        ))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            field,
            format!("must be >= 0, got {}", fmt_f(v)),
        ))
    }
}

fn probability(field: &str, v: f64) -> Result<(), ConfigError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            field,
            format!("must be a probability in [0, 1], got {}", fmt_f(v)),
        ))
    }
}

fn in_range_u32(field: &str, v: u32, lo: u32, hi: u32) -> Result<(), ConfigError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            field,
            format!("must be in [{lo}, {hi}], got {v}"),
        ))
    }
}

fn field_of_view(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 && v <= PI {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            field,
            format!("must be in (0, pi] rad, got {}", fmt_f(v)),
        ))
    }
}

/// Checks a colour: components finite in [0, 1] and `a > 0` (`a = 0` is
/// reserved for "nothing seen"). On failure returns (field path, problem).
pub(crate) fn check_colour(path: &str, c: &Rgba) -> Result<(), (String, String)> {
    for (name, v) in [("r", c.r), ("g", c.g), ("b", c.b), ("a", c.a)] {
        if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
            return Err((
                format!("{path}.{name}"),
                format!("must be in [0, 1], got {v}"),
            ));
        }
    }
    if c.a <= 0.0 {
        return Err((
            format!("{path}.a"),
            format!("must be > 0 (a = 0 means \"nothing seen\"), got {}", c.a),
        ));
    }
    Ok(())
}

fn colour(field: &str, c: &Rgba) -> Result<(), ConfigError> {
    check_colour(field, c).map_err(|(f, p)| ConfigError::invalid(f, p))
}

fn mount(field: &str, m: &SensorMount, footprint_radius: f64) -> Result<(), ConfigError> {
    finite(&format!("{field}.x"), m.x)?;
    finite(&format!("{field}.y"), m.y)?;
    if !(m.yaw.is_finite() && m.yaw.abs() <= PI) {
        return Err(ConfigError::invalid(
            format!("{field}.yaw"),
            format!("must be in [-pi, pi] rad, got {}", fmt_f(m.yaw)),
        ));
    }
    let r = m.x.hypot(m.y);
    if r > footprint_radius {
        return Err(ConfigError::invalid(
            field,
            format!(
                "must lie within robot.footprint_radius ({footprint_radius} m) of the robot centre, got {r} m"
            ),
        ));
    }
    Ok(())
}

impl WorldConfig {
    /// Checks every value: finiteness, signs, ranges (sensor min < max, fields
    /// of view in (0, π]), and that single objects can fit in the arena. The
    /// first violation is returned, naming its field (`robot.wheel_radius must
    /// be > 0, got -0.1`).
    ///
    /// Whether *all* obstacles fit together is only known by trying:
    /// [`Scenario::generate`](crate::Scenario::generate) reports
    /// [`CannotPlace`](crate::ScenarioError::CannotPlace).
    pub fn validate(&self) -> Result<(), ConfigError> {
        // Physics first: other checks use dt.
        let dt = self.physics.dt;
        positive("physics.dt", dt)?;

        // Arena.
        let a = &self.arena;
        positive("arena.size_x", a.size_x)?;
        positive("arena.size_y", a.size_y)?;
        let min_size = a.size_x.min(a.size_y);

        // Robot.
        let r = &self.robot;
        positive("robot.wheel_radius", r.wheel_radius)?;
        positive("robot.axle_length", r.axle_length)?;
        positive("robot.footprint_radius", r.footprint_radius)?;
        positive("robot.max_wheel_speed", r.max_wheel_speed)?;
        let step_travel = r.max_wheel_speed * r.wheel_radius * dt;
        if !(step_travel < r.footprint_radius) {
            return Err(ConfigError::invalid(
                "robot.max_wheel_speed",
                format!(
                    "is too large for physics.dt: one step may travel {step_travel} m, \
                     which must be < robot.footprint_radius ({} m) so that collisions cannot be skipped",
                    r.footprint_radius
                ),
            ));
        }
        let step_turn = 2.0 * r.max_wheel_speed * r.wheel_radius / r.axle_length * dt;
        if !(step_turn < PI) {
            return Err(ConfigError::invalid(
                "robot.max_wheel_speed",
                format!(
                    "is too large for physics.dt: one step may turn {step_turn} rad, which must be < pi"
                ),
            ));
        }

        // Ultrasonic.
        let u = &self.ultrasonic;
        mount("ultrasonic.left", &u.left, r.footprint_radius)?;
        mount("ultrasonic.right", &u.right, r.footprint_radius)?;
        non_negative("ultrasonic.min_range", u.min_range)?;
        positive("ultrasonic.max_range", u.max_range)?;
        if !(u.min_range < u.max_range) {
            return Err(ConfigError::invalid(
                "ultrasonic.max_range",
                format!(
                    "must be > ultrasonic.min_range ({}), got {}",
                    u.min_range, u.max_range
                ),
            ));
        }
        field_of_view("ultrasonic.field_of_view", u.field_of_view)?;
        in_range_u32("ultrasonic.rays", u.rays, 1, MAX_RAYS)?;
        non_negative("ultrasonic.noise_std", u.noise_std)?;
        non_negative("ultrasonic.noise_fraction", u.noise_fraction)?;
        probability("ultrasonic.miss_probability", u.miss_probability)?;

        // Colour.
        let c = &self.colour;
        mount("colour.left", &c.left, r.footprint_radius)?;
        mount("colour.right", &c.right, r.footprint_radius)?;
        positive("colour.max_range", c.max_range)?;
        field_of_view("colour.field_of_view", c.field_of_view)?;
        in_range_u32("colour.rays", c.rays, 1, MAX_RAYS)?;
        non_negative("colour.intensity_noise_std", c.intensity_noise_std)?;
        probability("colour.miss_probability", c.miss_probability)?;

        // Obstacles.
        let o = &self.obstacles;
        in_range_u32("obstacles.count", o.count, 0, MAX_OBSTACLES)?;
        positive("obstacles.min_side", o.min_side)?;
        positive("obstacles.max_side", o.max_side)?;
        if o.max_side < o.min_side {
            return Err(ConfigError::invalid(
                "obstacles.max_side",
                format!(
                    "must be >= obstacles.min_side ({}), got {}",
                    o.min_side, o.max_side
                ),
            ));
        }
        non_negative("obstacles.min_gap", o.min_gap)?;
        non_negative("obstacles.wall_margin", o.wall_margin)?;
        if o.count > 0 && !(o.max_side + 2.0 * o.wall_margin <= min_size) {
            return Err(ConfigError::invalid(
                "obstacles.max_side",
                format!(
                    "plus 2 * obstacles.wall_margin ({}) must fit in the arena's smaller side ({min_size} m), got {}",
                    o.wall_margin, o.max_side
                ),
            ));
        }
        colour("obstacles.colour", &o.colour)?;
        non_negative("obstacles.speed", o.speed)?;
        non_negative("obstacles.yaw_rate", o.yaw_rate)?;
        // No point of an obstacle may move a footprint radius in one step
        // (a rectangle's farthest point is max_side / sqrt(2) from its centre).
        let obstacle_step = (o.speed + o.yaw_rate * o.max_side * FRAC_1_SQRT_2) * dt;
        if !(obstacle_step < r.footprint_radius) {
            return Err(ConfigError::invalid(
                "obstacles.speed",
                format!(
                    "is too large for physics.dt: with obstacles.yaw_rate ({} rad/s) a point of an obstacle may move {obstacle_step} m in one step, \
                     which must be < robot.footprint_radius ({} m) so that collisions cannot be skipped; got {} m/s",
                    o.yaw_rate, r.footprint_radius, o.speed
                ),
            ));
        }

        // Target.
        let t = &self.target;
        positive("target.radius", t.radius)?;
        non_negative("target.clearance", t.clearance)?;
        colour("target.colour", &t.colour)?;
        if t.colour == o.colour {
            return Err(ConfigError::invalid(
                "target.colour",
                format!(
                    "must differ from obstacles.colour so the colour sensors can tell them apart, got {:?} for both",
                    t.colour
                ),
            ));
        }
        if !(t.radius + t.clearance > r.footprint_radius) {
            return Err(ConfigError::invalid(
                "target.clearance",
                format!(
                    "plus target.radius ({}) must exceed robot.footprint_radius ({}) so a robot centred on the target touches nothing, got {}",
                    t.radius, r.footprint_radius, t.clearance
                ),
            ));
        }
        if !(2.0 * (t.radius + t.clearance) < min_size) {
            return Err(ConfigError::invalid(
                "target.clearance",
                format!(
                    "the target disc plus its clearance (2 * ({} + {}) m) must fit in the arena's smaller side ({min_size} m)",
                    t.radius, t.clearance
                ),
            ));
        }

        // Episode.
        let e = &self.episode;
        positive("episode.target_reached_distance", e.target_reached_distance)?;
        positive("episode.timeout", e.timeout)?;
        let steps = (e.timeout / dt).round();
        if !(1.0..=MAX_EPISODE_STEPS).contains(&steps) {
            return Err(ConfigError::invalid(
                "episode.timeout",
                format!(
                    "must be between physics.dt ({dt} s) and {MAX_EPISODE_STEPS} steps, got {} s",
                    e.timeout
                ),
            ));
        }
        positive(
            "episode.min_start_target_distance",
            e.min_start_target_distance,
        )?;
        if !(e.min_start_target_distance > e.target_reached_distance) {
            return Err(ConfigError::invalid(
                "episode.min_start_target_distance",
                format!(
                    "must be > episode.target_reached_distance ({}), got {}",
                    e.target_reached_distance, e.min_start_target_distance
                ),
            ));
        }
        let diag = a.size_x.hypot(a.size_y);
        if !(e.min_start_target_distance < diag) {
            return Err(ConfigError::invalid(
                "episode.min_start_target_distance",
                format!(
                    "must be < the arena diagonal ({diag} m), got {}",
                    e.min_start_target_distance
                ),
            ));
        }
        non_negative("episode.start_clearance", e.start_clearance)?;
        if !(2.0 * (r.footprint_radius + e.start_clearance) < min_size) {
            return Err(ConfigError::invalid(
                "episode.start_clearance",
                format!(
                    "the robot footprint plus its start clearance (2 * ({} + {}) m) must fit in the arena's smaller side ({min_size} m)",
                    r.footprint_radius, e.start_clearance
                ),
            ));
        }
        in_range_u32(
            "episode.placement_attempts",
            e.placement_attempts,
            1,
            MAX_PLACEMENT_ATTEMPTS,
        )?;
        Ok(())
    }

    /// Number of physics steps after which an episode times out
    /// (`round(episode.timeout / physics.dt)`). Meaningful for a validated config.
    pub fn timeout_steps(&self) -> u64 {
        let s = (self.episode.timeout / self.physics.dt).round();
        if s.is_finite() && s >= 1.0 {
            s.min(MAX_EPISODE_STEPS) as u64
        } else {
            1
        }
    }
}
