//! Shared helpers for the integration tests.
#![allow(dead_code)]

use snn_nav_world::{Obstacle, Pose2, Rgba, Scenario, Target, WorldConfig};

/// Path of the shipped parameter file.
pub const CONFIG_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../config/simulator.yaml");

/// The `world` section of the shipped `config/simulator.yaml`.
pub fn shipped_config() -> WorldConfig {
    let text = std::fs::read_to_string(CONFIG_PATH).expect("read config/simulator.yaml");
    config_from_yaml(&text).expect("parse the world section")
}

/// Parses `simulator.ros__parameters.world` of a ROS 2 parameter file.
pub fn config_from_yaml(text: &str) -> Result<WorldConfig, String> {
    let doc: serde_yaml_ng::Value = serde_yaml_ng::from_str(text).map_err(|e| e.to_string())?;
    let world = doc
        .get("simulator")
        .and_then(|v| v.get("ros__parameters"))
        .and_then(|v| v.get("world"))
        .ok_or("no simulator.ros__parameters.world")?
        .clone();
    serde_yaml_ng::from_value(world).map_err(|e| e.to_string())
}

pub fn obstacle_colour(cfg: &WorldConfig) -> Rgba {
    cfg.obstacles.colour
}

pub fn target_colour(cfg: &WorldConfig) -> Rgba {
    cfg.target.colour
}

/// An obstacle of the configured colour.
pub fn obstacle(cfg: &WorldConfig, center: [f64; 2], half_extents: [f64; 2], yaw: f64) -> Obstacle {
    Obstacle::fixed(center, half_extents, yaw, cfg.obstacles.colour)
}

/// A hand-built scenario with the configured target radius and colours.
pub fn scene(
    cfg: &WorldConfig,
    obstacles: Vec<Obstacle>,
    target: [f64; 2],
    start: Pose2,
) -> Scenario {
    Scenario {
        seed: None,
        obstacles,
        target: Target {
            position: target,
            radius: cfg.target.radius,
            colour: cfg.target.colour,
        },
        start,
    }
}

/// A config with a large empty arena (for motion tests far from walls).
pub fn big_arena(mut cfg: WorldConfig, size: f64) -> WorldConfig {
    cfg.arena.size_x = size;
    cfg.arena.size_y = size;
    cfg
}

pub fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tol {tol})");
}
