//! The shipped parameter file and config validation.

mod common;

use common::*;
use snn_nav_world::{ConfigError, WorldConfig};

#[test]
fn shipped_config_loads_and_validates() {
    let cfg = shipped_config();
    cfg.validate().expect("shipped config is valid");
    // Plausible TurtleBot3-Burger-like numbers.
    let v_max = cfg.robot.max_wheel_speed * cfg.robot.wheel_radius;
    assert_close(v_max, 0.22, 0.005, "top speed");
    assert_eq!(cfg.physics.dt, 0.001);
    assert_eq!(cfg.obstacles.count, 3);
    assert!(cfg.ultrasonic.min_range < cfg.ultrasonic.max_range);
    assert_ne!(cfg.obstacles.colour, cfg.target.colour);
    assert_eq!(
        cfg.timeout_steps(),
        (cfg.episode.timeout / cfg.physics.dt).round() as u64
    );
}

#[test]
fn every_shipped_parameter_has_a_unit_comment() {
    let text = std::fs::read_to_string(CONFIG_PATH).unwrap();
    // Every `key: value` line below `world:` (deeper indented) needs a comment.
    let mut world_indent = None;
    let mut checked = 0;
    for line in text.lines() {
        let t = line.trim();
        let indent = line.len() - line.trim_start().len();
        if t.starts_with("world:") {
            world_indent = Some(indent);
            continue;
        }
        let Some(wi) = world_indent else { continue };
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        if indent <= wi {
            break; // past the world section
        }
        let (key, rest) = t.split_once(':').expect("key: value");
        let value = rest.split('#').next().unwrap().trim();
        if value.is_empty() {
            continue; // a map header
        }
        assert!(
            rest.contains('#'),
            "parameter `{key}` has no comment with its unit: {line}"
        );
        checked += 1;
    }
    let in_world = world_indent.is_some() && checked >= 30;
    assert!(in_world, "no world: section");
}

#[test]
fn config_round_trips_through_serde() {
    let cfg = shipped_config();
    let json = serde_json::to_string(&cfg).unwrap();
    let back: WorldConfig = serde_json::from_str(&json).unwrap();
    assert_eq!(cfg, back);
}

#[test]
fn unknown_field_is_refused() {
    let text = std::fs::read_to_string(CONFIG_PATH).unwrap().replace(
        "wheel_radius: 0.033",
        "wheel_radius: 0.033\n        wheel_radious: 0.1",
    );
    let err = config_from_yaml(&text).unwrap_err();
    assert!(err.contains("wheel_radious"), "{err}");
}

#[test]
fn missing_field_is_refused() {
    let text = std::fs::read_to_string(CONFIG_PATH)
        .unwrap()
        .replace("axle_length: 0.160", "");
    let err = config_from_yaml(&text).unwrap_err();
    assert!(err.contains("axle_length"), "{err}");
}

fn refused(mutate: impl FnOnce(&mut WorldConfig)) -> ConfigError {
    let mut cfg = shipped_config();
    mutate(&mut cfg);
    cfg.validate().expect_err("must be refused")
}

#[test]
fn wheel_radius_error_names_field_and_value() {
    let e = refused(|c| c.robot.wheel_radius = -0.1);
    assert_eq!(e.to_string(), "robot.wheel_radius must be > 0, got -0.1");
    assert_eq!(e.field(), "robot.wheel_radius");
}

#[test]
fn invalid_values_name_their_field() {
    type Mutation = Box<dyn Fn(&mut WorldConfig)>;
    let cases: Vec<(&str, Mutation)> = vec![
        ("physics.dt", Box::new(|c| c.physics.dt = f64::NAN)),
        ("physics.dt", Box::new(|c| c.physics.dt = 0.0)),
        ("arena.size_x", Box::new(|c| c.arena.size_x = -4.0)),
        ("arena.size_y", Box::new(|c| c.arena.size_y = f64::INFINITY)),
        ("robot.axle_length", Box::new(|c| c.robot.axle_length = 0.0)),
        (
            "robot.footprint_radius",
            Box::new(|c| c.robot.footprint_radius = f64::NAN),
        ),
        (
            "robot.max_wheel_speed",
            Box::new(|c| c.robot.max_wheel_speed = -1.0),
        ),
        (
            "robot.max_wheel_speed",
            Box::new(|c| c.robot.max_wheel_speed = 1e6),
        ),
        (
            "ultrasonic.left.x",
            Box::new(|c| c.ultrasonic.left.x = f64::NAN),
        ),
        (
            "ultrasonic.right.yaw",
            Box::new(|c| c.ultrasonic.right.yaw = 4.0),
        ),
        ("ultrasonic.left", Box::new(|c| c.ultrasonic.left.x = 0.5)),
        (
            "ultrasonic.min_range",
            Box::new(|c| c.ultrasonic.min_range = -0.02),
        ),
        (
            "ultrasonic.max_range",
            Box::new(|c| c.ultrasonic.max_range = 0.01),
        ),
        (
            "ultrasonic.field_of_view",
            Box::new(|c| c.ultrasonic.field_of_view = 0.0),
        ),
        (
            "ultrasonic.field_of_view",
            Box::new(|c| c.ultrasonic.field_of_view = 4.0),
        ),
        ("ultrasonic.rays", Box::new(|c| c.ultrasonic.rays = 0)),
        (
            "ultrasonic.rays",
            Box::new(|c| c.ultrasonic.rays = 1_000_000),
        ),
        (
            "ultrasonic.noise_std",
            Box::new(|c| c.ultrasonic.noise_std = -0.1),
        ),
        (
            "colour.right.y",
            Box::new(|c| c.colour.right.y = f64::NEG_INFINITY),
        ),
        ("colour.max_range", Box::new(|c| c.colour.max_range = 0.0)),
        (
            "colour.field_of_view",
            Box::new(|c| c.colour.field_of_view = f64::NAN),
        ),
        ("colour.rays", Box::new(|c| c.colour.rays = 0)),
        (
            "colour.intensity_noise_std",
            Box::new(|c| c.colour.intensity_noise_std = f64::NAN),
        ),
        ("obstacles.count", Box::new(|c| c.obstacles.count = 100_000)),
        (
            "obstacles.min_side",
            Box::new(|c| c.obstacles.min_side = 0.0),
        ),
        (
            "obstacles.max_side",
            Box::new(|c| c.obstacles.max_side = 0.1),
        ),
        (
            "obstacles.max_side",
            Box::new(|c| c.obstacles.max_side = 3.9),
        ),
        (
            "obstacles.min_gap",
            Box::new(|c| c.obstacles.min_gap = -1.0),
        ),
        (
            "obstacles.wall_margin",
            Box::new(|c| c.obstacles.wall_margin = f64::NAN),
        ),
        (
            "obstacles.colour.g",
            Box::new(|c| c.obstacles.colour.g = 1.5),
        ),
        (
            "obstacles.colour.a",
            Box::new(|c| c.obstacles.colour.a = 0.0),
        ),
        (
            "target.colour.r",
            Box::new(|c| c.target.colour.r = f32::NAN),
        ),
        (
            "target.colour",
            Box::new(|c| c.target.colour = c.obstacles.colour),
        ),
        ("target.radius", Box::new(|c| c.target.radius = -0.1)),
        ("target.clearance", Box::new(|c| c.target.clearance = -0.1)),
        ("target.clearance", Box::new(|c| c.target.clearance = 0.0)),
        (
            "episode.target_reached_distance",
            Box::new(|c| c.episode.target_reached_distance = 0.0),
        ),
        ("episode.timeout", Box::new(|c| c.episode.timeout = -5.0)),
        ("episode.timeout", Box::new(|c| c.episode.timeout = 1e-9)),
        (
            "episode.min_start_target_distance",
            Box::new(|c| c.episode.min_start_target_distance = 0.1),
        ),
        (
            "episode.min_start_target_distance",
            Box::new(|c| c.episode.min_start_target_distance = 10.0),
        ),
        (
            "episode.start_clearance",
            Box::new(|c| c.episode.start_clearance = f64::NAN),
        ),
        (
            "episode.start_clearance",
            Box::new(|c| c.episode.start_clearance = 3.0),
        ),
        (
            "episode.placement_attempts",
            Box::new(|c| c.episode.placement_attempts = 0),
        ),
    ];
    for (field, mutate) in cases {
        let e = refused(mutate);
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().starts_with(field), "{e}");
    }
}

#[test]
fn invalid_motion_and_noise_values_name_their_parameter() {
    type Mutation = Box<dyn Fn(&mut WorldConfig)>;
    let cases: Vec<(&str, Mutation)> = vec![
        ("obstacles.speed", Box::new(|c| c.obstacles.speed = -0.1)),
        (
            "obstacles.speed",
            Box::new(|c| c.obstacles.speed = f64::NAN),
        ),
        // One step would carry an obstacle past a footprint radius.
        ("obstacles.speed", Box::new(|c| c.obstacles.speed = 200.0)),
        (
            "obstacles.yaw_rate",
            Box::new(|c| c.obstacles.yaw_rate = f64::NAN),
        ),
        (
            "obstacles.yaw_rate",
            Box::new(|c| c.obstacles.yaw_rate = -1.0),
        ),
        (
            "ultrasonic.noise_fraction",
            Box::new(|c| c.ultrasonic.noise_fraction = f64::NAN),
        ),
        (
            "ultrasonic.noise_fraction",
            Box::new(|c| c.ultrasonic.noise_fraction = -0.01),
        ),
        (
            "ultrasonic.miss_probability",
            Box::new(|c| c.ultrasonic.miss_probability = 1.5),
        ),
        (
            "ultrasonic.miss_probability",
            Box::new(|c| c.ultrasonic.miss_probability = -0.1),
        ),
        (
            "colour.miss_probability",
            Box::new(|c| c.colour.miss_probability = f64::NAN),
        ),
        (
            "colour.miss_probability",
            Box::new(|c| c.colour.miss_probability = 1.0 + 1e-9),
        ),
    ];
    for (field, mutate) in cases {
        let e = refused(|c| mutate(c));
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().starts_with(field), "{e}");
    }
    // The bounds themselves are accepted.
    let mut cfg = shipped_config();
    cfg.ultrasonic.miss_probability = 1.0;
    cfg.colour.miss_probability = 0.0;
    cfg.obstacles.speed = 0.5;
    cfg.obstacles.yaw_rate = 2.0;
    cfg.validate().unwrap();
}
