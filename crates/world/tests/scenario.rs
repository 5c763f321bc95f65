//! Scenario generation, validation and JSON.

mod common;

use std::time::{Duration, Instant};

use common::*;
use snn_nav_world::{Obstacle, Pose2, Scenario, ScenarioError, ScenarioSet, World};

/// Corners of a rotated rectangle.
fn corners(o: &Obstacle) -> [[f64; 2]; 4] {
    let (s, c) = o.yaw.sin_cos();
    let [hx, hy] = o.half_extents;
    [[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]]
        .map(|[x, y]| [o.center[0] + c * x - s * y, o.center[1] + s * x + c * y])
}

/// Distance from a point to a rotated rectangle (0 inside). Independent of
/// the library's implementation.
fn point_rect(p: [f64; 2], o: &Obstacle) -> f64 {
    let (s, c) = o.yaw.sin_cos();
    let dx = p[0] - o.center[0];
    let dy = p[1] - o.center[1];
    let lx = (c * dx + s * dy).abs() - o.half_extents[0];
    let ly = (-s * dx + c * dy).abs() - o.half_extents[1];
    lx.max(0.0).hypot(ly.max(0.0))
}

fn seg_seg(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let cross = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| {
        (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
    };
    let (d1, d2, d3, d4) = (
        cross(c, d, a),
        cross(c, d, b),
        cross(a, b, c),
        cross(a, b, d),
    );
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    let ps = |p: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        let (vx, vy) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * vx + (p[1] - a[1]) * vy) / (vx * vx + vy * vy)).clamp(0.0, 1.0);
        (p[0] - a[0] - t * vx).hypot(p[1] - a[1] - t * vy)
    };
    ps(a, c, d)
        .min(ps(b, c, d))
        .min(ps(c, a, b))
        .min(ps(d, a, b))
}

/// Distance between two rotated rectangles (0 if they overlap): edge-edge
/// distances, plus containment.
fn rect_rect(a: &Obstacle, b: &Obstacle) -> f64 {
    let ca = corners(a);
    let cb = corners(b);
    if point_rect(ca[0], b) == 0.0 || point_rect(cb[0], a) == 0.0 {
        return 0.0;
    }
    let mut d = f64::INFINITY;
    for i in 0..4 {
        for j in 0..4 {
            d = d.min(seg_seg(ca[i], ca[(i + 1) % 4], cb[j], cb[(j + 1) % 4]));
        }
    }
    d
}

#[test]
fn generated_scenarios_meet_every_invariant() {
    let cfg = shipped_config();
    let (hx, hy) = (0.5 * cfg.arena.size_x, 0.5 * cfg.arena.size_y);
    let oc = &cfg.obstacles;
    let tol = 1e-9;
    for seed in 0..2000u64 {
        let s = Scenario::generate(&cfg, seed).unwrap();
        assert_eq!(s.seed, Some(seed));
        assert_eq!(s.obstacles.len(), oc.count as usize);
        for (i, o) in s.obstacles.iter().enumerate() {
            for h in o.half_extents {
                assert!(
                    2.0 * h >= oc.min_side && 2.0 * h <= oc.max_side,
                    "seed {seed}: side {}",
                    2.0 * h
                );
            }
            assert!((-std::f64::consts::FRAC_PI_2..std::f64::consts::FRAC_PI_2).contains(&o.yaw));
            assert_eq!(o.colour, oc.colour);
            for [x, y] in corners(o) {
                assert!(
                    x.abs() <= hx - oc.wall_margin + tol,
                    "seed {seed}: obstacle {i} near a wall"
                );
                assert!(
                    y.abs() <= hy - oc.wall_margin + tol,
                    "seed {seed}: obstacle {i} near a wall"
                );
            }
            for (j, p) in s.obstacles.iter().enumerate().skip(i + 1) {
                let d = rect_rect(o, p);
                assert!(
                    d >= oc.min_gap - tol,
                    "seed {seed}: obstacles {i} and {j} {d} m apart"
                );
            }
        }
        let t = &s.target;
        let reach = t.radius + cfg.target.clearance;
        assert_eq!(t.radius, cfg.target.radius);
        assert_eq!(t.colour, cfg.target.colour);
        assert!(t.position[0].abs() <= hx - reach + tol && t.position[1].abs() <= hy - reach + tol);
        for o in &s.obstacles {
            assert!(
                point_rect(t.position, o) >= reach - tol,
                "seed {seed}: target too close"
            );
        }
        let st = s.start;
        let sreach = cfg.robot.footprint_radius + cfg.episode.start_clearance;
        assert!(st.x.abs() <= hx - sreach + tol && st.y.abs() <= hy - sreach + tol);
        for o in &s.obstacles {
            assert!(
                point_rect([st.x, st.y], o) >= sreach - tol,
                "seed {seed}: start too close"
            );
        }
        assert!(st.theta > -std::f64::consts::PI && st.theta <= std::f64::consts::PI);
        assert!(s.start_target_distance() >= cfg.episode.min_start_target_distance);
        s.validate(&cfg).unwrap();
    }
}

#[test]
fn axis_aligned_when_random_yaw_is_off() {
    let mut cfg = shipped_config();
    cfg.obstacles.random_yaw = false;
    cfg.obstacles.count = 6;
    for seed in 0..200 {
        let s = Scenario::generate(&cfg, seed).unwrap();
        assert!(s.obstacles.iter().all(|o| o.yaw == 0.0));
        for (i, a) in s.obstacles.iter().enumerate() {
            for b in &s.obstacles[i + 1..] {
                let gx = (a.center[0] - b.center[0]).abs() - a.half_extents[0] - b.half_extents[0];
                let gy = (a.center[1] - b.center[1]).abs() - a.half_extents[1] - b.half_extents[1];
                let d = gx.max(0.0).hypot(gy.max(0.0));
                assert!(
                    d >= cfg.obstacles.min_gap - 1e-9,
                    "seed {seed}: {d} {a:?} {b:?} (independent: {})",
                    rect_rect(a, b)
                );
            }
        }
    }
}

#[test]
fn generation_is_deterministic() {
    let cfg = shipped_config();
    for seed in [0, 1, 42, u64::MAX] {
        assert_eq!(
            Scenario::generate(&cfg, seed).unwrap(),
            Scenario::generate(&cfg, seed).unwrap()
        );
    }
    let a = Scenario::generate(&cfg, 1).unwrap();
    let b = Scenario::generate(&cfg, 2).unwrap();
    assert_ne!(a.obstacles, b.obstacles);
    assert_ne!(a.start, b.start);
    // Pinned: a change of the generator shows up here (and changes every
    // saved experiment), so it must be deliberate.
    let s = Scenario::generate(&cfg, 42).unwrap();
    assert_eq!(
        s.start,
        Pose2::new(
            -1.6143205133245109,
            0.27512666520487716,
            -0.20816166531586378
        )
    );
    assert_eq!(
        s.obstacles[0].center,
        [0.6127197023914623, 0.8389489959419978]
    );
}

#[test]
fn zero_obstacles_is_fine() {
    let mut cfg = shipped_config();
    cfg.obstacles.count = 0;
    let s = Scenario::generate(&cfg, 9).unwrap();
    assert!(s.obstacles.is_empty());
    World::new(&cfg, s, 0).unwrap();
}

#[test]
fn too_many_huge_obstacles_cannot_be_placed() {
    let mut cfg = shipped_config();
    cfg.obstacles.count = 50;
    cfg.obstacles.min_side = 1.0;
    cfg.obstacles.max_side = 1.2;
    cfg.validate().expect("each obstacle fits on its own");
    let t0 = Instant::now();
    let e = Scenario::generate(&cfg, 7).unwrap_err();
    assert!(
        t0.elapsed() < Duration::from_secs(5),
        "bounded: {:?}",
        t0.elapsed()
    );
    match &e {
        ScenarioError::CannotPlace { what, attempts } => {
            assert!(
                what.starts_with("obstacle ") && what.ends_with(" of 50"),
                "{what}"
            );
            assert_eq!(*attempts, cfg.episode.placement_attempts);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("cannot place obstacle"), "{e}");
}

#[test]
fn unreachable_start_distance_cannot_be_placed() {
    let mut cfg = shipped_config();
    cfg.episode.min_start_target_distance = 5.5;
    cfg.validate().unwrap();
    let e = Scenario::generate(&cfg, 7).unwrap_err();
    assert!(
        matches!(&e, ScenarioError::CannotPlace { what, .. } if what == "start pose"),
        "{e}"
    );
}

#[test]
fn invalid_config_is_reported_by_generate() {
    let mut cfg = shipped_config();
    cfg.robot.wheel_radius = -0.1;
    let e = Scenario::generate(&cfg, 0).unwrap_err();
    assert!(matches!(e, ScenarioError::Config(_)));
    assert!(
        e.to_string()
            .contains("robot.wheel_radius must be > 0, got -0.1"),
        "{e}"
    );
}

fn invalid(mutate: impl FnOnce(&mut Scenario)) -> String {
    let cfg = shipped_config();
    let mut s = Scenario::generate(&cfg, 3).unwrap();
    mutate(&mut s);
    let e = s.validate(&cfg).expect_err("must be refused");
    assert!(World::new(&cfg, s, 0).is_err());
    e.to_string()
}

#[test]
fn validate_names_the_culprit() {
    type Mutation = Box<dyn FnOnce(&mut Scenario)>;
    let cases: Vec<(&str, Mutation)> = vec![
        (
            "scenario.obstacles[1].center[0] must be finite",
            Box::new(|s| s.obstacles[1].center[0] = f64::NAN),
        ),
        (
            "scenario.obstacles[0].half_extents[1] must be > 0",
            Box::new(|s| s.obstacles[0].half_extents[1] = -0.2),
        ),
        (
            "scenario.obstacles[2].yaw must be finite",
            Box::new(|s| s.obstacles[2].yaw = f64::INFINITY),
        ),
        (
            "scenario.obstacles[2].colour.a must be in [0, 1]",
            Box::new(|s| s.obstacles[2].colour.a = 2.0),
        ),
        (
            "scenario.obstacles[0] must lie inside the arena",
            Box::new(|s| s.obstacles[0].center = [1.9, 0.0]),
        ),
        (
            "scenario.target.radius must be > 0",
            Box::new(|s| s.target.radius = 0.0),
        ),
        (
            "scenario.target.position[1] must be finite",
            Box::new(|s| s.target.position[1] = f64::NAN),
        ),
        (
            "scenario.target disc must lie inside the arena",
            Box::new(|s| s.target.position = [1.95, 0.0]),
        ),
        (
            "scenario.target must not touch scenario.obstacles[1]",
            Box::new(|s| s.target.position = s.obstacles[1].center),
        ),
        (
            "scenario.start.theta must be finite",
            Box::new(|s| s.start.theta = f64::NAN),
        ),
        (
            "scenario.start footprint (radius 0.105 m) must not touch the walls",
            Box::new(|s| s.start.x = 1.95),
        ),
        (
            "scenario.start footprint (radius 0.105 m) must not touch scenario.obstacles[0]",
            Box::new(|s| {
                s.start.x = s.obstacles[0].center[0];
                s.start.y = s.obstacles[0].center[1];
            }),
        ),
        (
            "scenario.start must be farther from the target",
            Box::new(|s| {
                s.start.x = s.target.position[0] + 0.1;
                s.start.y = s.target.position[1];
            }),
        ),
    ];
    for (prefix, mutate) in cases {
        let msg = invalid(mutate);
        assert!(
            msg.starts_with(prefix),
            "expected `{prefix}...`, got `{msg}`"
        );
    }
}

#[test]
fn hand_built_scenarios_need_not_follow_the_generator() {
    let cfg = shipped_config();
    // Overlapping, oversized obstacles are physically fine.
    let s = scene(
        &cfg,
        vec![
            obstacle(&cfg, [0.0, 0.0], [1.5, 0.1], 0.0),
            obstacle(&cfg, [0.0, 0.0], [0.1, 1.5], 0.3),
        ],
        [1.5, 1.5],
        Pose2::new(-1.5, -1.5, 7.0),
    );
    s.validate(&cfg).unwrap();
    let w = World::new(&cfg, s, 0).unwrap();
    assert_close(
        w.pose().theta,
        7.0 - 2.0 * std::f64::consts::PI,
        1e-12,
        "wrapped start heading",
    );
}

#[test]
fn scenario_json_round_trip_is_exact() {
    let cfg = shipped_config();
    for seed in 0..200 {
        let s = Scenario::generate(&cfg, seed).unwrap();
        let json = s.to_json();
        let back = Scenario::from_json(&json).unwrap();
        assert_eq!(back, s, "seed {seed}");
        assert_eq!(back.to_json(), json);
    }
    let hand = scene(&cfg, vec![], [1.0, 1.0], Pose2::new(0.1, 0.2, 0.3));
    assert_eq!(Scenario::from_json(&hand.to_json()).unwrap(), hand);
    assert!(hand.to_json().contains("\"seed\": null"));
}

#[test]
fn scenario_set_json_round_trip() {
    let cfg = shipped_config();
    let set = ScenarioSet::generate(&cfg, 100, 25).unwrap();
    assert_eq!(set.scenarios.len(), 25);
    assert_eq!(set.scenarios[3].seed, Some(103));
    assert_eq!(set.scenarios[3], Scenario::generate(&cfg, 103).unwrap());
    let json = set.to_json();
    let back = ScenarioSet::from_json(&json).unwrap();
    assert_eq!(back, set);
    back.validate(&cfg).unwrap();
    let empty = ScenarioSet::default();
    assert_eq!(ScenarioSet::from_json(&empty.to_json()).unwrap(), empty);

    let mut bad = set;
    bad.scenarios[7].target.radius = -1.0;
    let e = bad.validate(&cfg).unwrap_err().to_string();
    assert!(
        e.starts_with("scenarios[7].target.radius must be > 0"),
        "{e}"
    );
}

#[test]
fn malformed_json_is_a_clear_error() {
    for (text, needle) in [
        ("", "EOF"),
        ("{", "EOF"),
        ("{\"seed\": 1}", "missing field `obstacles`"),
        ("[1, 2]", "invalid type"),
        (
            "{\"seed\": null, \"obstacles\": [], \"target\": {\"position\": [0, 0], \"radius\": 0.1, \"colour\": {\"r\": 1, \"g\": 0, \"b\": 0, \"a\": 1}}, \"start\": {\"x\": 0, \"y\": 0, \"theta\": 0}, \"extra\": 1}",
            "unknown field `extra`",
        ),
        (
            "{\"seed\": -3, \"obstacles\": [], \"target\": null, \"start\": null}",
            "invalid value",
        ),
    ] {
        let e = Scenario::from_json(text).unwrap_err();
        assert!(matches!(e, ScenarioError::Json { .. }));
        let cause = std::error::Error::source(&e).expect("the serde_json error is kept");
        assert!(
            cause
                .downcast_ref::<std::sync::Arc<serde_json::Error>>()
                .is_some(),
            "{cause:?}"
        );
        let msg = e.to_string();
        assert!(msg.starts_with("invalid scenario JSON: "), "{msg}");
        assert!(msg.contains(needle), "`{text}`: {msg}");
        assert!(msg.contains("line"), "{msg}");
    }
    let e = ScenarioSet::from_json("{\"scenarios\": [{}]}")
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing field"), "{e}");
    let e = ScenarioSet::from_json("{\"scenario\": []}")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `scenario`"), "{e}");
}

#[test]
fn non_finite_values_do_not_survive_json() {
    let cfg = shipped_config();
    let mut s = Scenario::generate(&cfg, 1).unwrap();
    s.start.x = f64::NAN;
    let json = s.to_json();
    assert!(Scenario::from_json(&json).is_err());
}
