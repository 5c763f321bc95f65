//! The robot's 2D world: arena, obstacles, differential drive, ultrasonic and
//! colour sensors, episodes. Pure (no I/O, no threads) and deterministic from
//! a seed.
//!
//! # Frames and units
//!
//! SI units throughout (m, s, rad, rad/s). The arena frame (the `odom` frame
//! of the simulator node) has its origin at the **centre** of the arena, x and
//! y along its sides, z up; headings are counter-clockwise from +x (REP-103).
//! The robot frame (`base_link`) is centred on the wheel axle, x forward, y
//! left. Ranges follow REP-117 (`+inf`: nothing in range, `-inf`: too close).
//!
//! # Use
//!
//! ```
//! # fn demo(cfg: &snn_nav_world::WorldConfig) -> Result<(), Box<dyn std::error::Error>> {
//! use snn_nav_world::{Scenario, WheelSpeeds, World, LEFT};
//! let scenario = Scenario::generate(cfg, 42)?;
//! let mut world = World::new(cfg, scenario, 7)?;
//! world.set_wheel_speeds(WheelSpeeds::new(5.0, 5.5))?;
//! while world.outcome().is_none() {
//!     world.advance(10); // 10 ms
//!     let r = world.sense();
//!     let _ = (r.ultrasonic[LEFT].range, r.colour[LEFT].intensity);
//! }
//! println!("{} after {} s", world.outcome().unwrap(), world.elapsed());
//! # Ok(()) }
//! ```
//!
//! Every number comes from a [`WorldConfig`] (shipped in
//! `config/simulator.yaml`); bad input is an error naming its culprit, never
//! a panic.
//!
//! # Model
//!
//! - **Robot**: differential drive with a circular footprint centred on the
//!   axle midpoint. Each step of `physics.dt` follows the exact arc of the
//!   current wheel speeds ([`kinematics`]). Commands over
//!   `robot.max_wheel_speed` are scaled down uniformly (both wheels by one
//!   factor), keeping the path's curvature; NaN/inf commands are refused and
//!   stop the robot.
//! - **Episode**: after each step (the robot moves, then the obstacles), in
//!   this order: footprint touching an obstacle or wall →
//!   [`Outcome::Collided`] (whichever of the two moved into the other); robot centre within
//!   `episode.target_reached_distance` of the target centre →
//!   [`Outcome::Reached`]; `episode.timeout` elapsed → [`Outcome::TimedOut`].
//!   Then the world is frozen (stopped, no time passes).
//! - **Obstacles**: rotated rectangles, static or moving at constant speed
//!   and yaw rate and bouncing off the walls, each other and the target's
//!   clearance disc ([`motion`]). Collision is an analytic disc-rectangle
//!   test; the target is a fixed marker (no collision, no echo, no
//!   occlusion).
//! - **Ultrasonic** ([`RangeReading`]): nearest echo of `ultrasonic.rays`
//!   rays in the cone, against obstacles (parry2d ray casts) and walls;
//!   REP-117 `±inf`.
//! - **Colour** ([`ColourReading`]): the most salient of the target and the
//!   obstacles in view, occluded by obstacles; walls have no colour.
//! - **Noise** ([`noise`]): optional Gaussian noise (ultrasonic: a constant
//!   part plus one proportional to the range) and missed readings, from the
//!   world's own Xoshiro256++ (seeded by `noise_seed`); the same draws per
//!   [`World::sense`] whatever is seen, so the stream does not depend on the
//!   scene.
//! - **Scenarios** ([`Scenario::generate`]): random non-overlapping
//!   obstacles, target and start, bounded attempts; saved and replayed bit
//!   for bit as JSON.

// Checks are written `!(value > limit)` on purpose: NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod error;
pub mod geometry;
pub mod kinematics;
pub mod motion;
pub mod noise;
pub mod scenario;
pub mod sensors;
mod world;

pub use config::{
    ArenaConfig, ColourConfig, EpisodeConfig, ObstaclesConfig, PhysicsConfig, RobotConfig,
    SensorMount, TargetConfig, UltrasonicConfig, WorldConfig,
};
pub use error::{CommandError, ConfigError, ScenarioError, WorldError};
pub use geometry::{Pose2, Rgba, wrap_angle};
pub use kinematics::{DiffDrive, WheelSpeeds};
pub use motion::ObstacleMotion;
pub use scenario::{Obstacle, Scenario, ScenarioSet, Target};
pub use sensors::{ColourReading, LEFT, RIGHT, RangeReading, SensorReadings};
pub use world::{CommandReport, EpisodeStats, GroundTruth, Outcome, World};
