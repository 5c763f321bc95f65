//! Moving obstacles: reproducible from the scenario seed, never overlapping
//! each other, the walls or the target's clearance disc, seen by the
//! sensors where they are, and colliding with the robot.

mod common;

use common::*;
use snn_nav_world::{
    LEFT, Obstacle, ObstacleMotion, Outcome, Pose2, Scenario, ScenarioSet, World, WorldConfig,
};

fn moving_config(count: u32, speed: f64, yaw_rate: f64) -> WorldConfig {
    let mut cfg = shipped_config();
    cfg.obstacles.count = count;
    cfg.obstacles.speed = speed;
    cfg.obstacles.yaw_rate = yaw_rate;
    cfg
}

/// Obstacle poses every `every` steps for `steps` steps.
fn track(cfg: &WorldConfig, s: &Scenario, steps: usize, every: usize) -> Vec<Vec<Pose2>> {
    let mut m = ObstacleMotion::new(cfg, s).unwrap();
    let mut out = Vec::new();
    for i in 0..steps {
        if i % every == 0 {
            out.push(m.poses().collect());
        }
        m.step();
    }
    out
}

#[test]
fn obstacle_paths_are_reproducible_from_the_seed() {
    let cfg = moving_config(5, 0.3, 0.8);
    let a = Scenario::generate(&cfg, 11).unwrap();
    assert_eq!(a, Scenario::generate(&cfg, 11).unwrap());
    assert!(a.has_moving_obstacles());
    for o in &a.obstacles {
        assert_close(o.velocity[0].hypot(o.velocity[1]), 0.3, 1e-12, "speed");
        assert!(o.yaw_rate.abs() <= 0.8);
    }
    let ta = track(&cfg, &a, 20_000, 50);
    assert_eq!(ta, track(&cfg, &a, 20_000, 50));
    // The obstacles did move.
    assert_ne!(ta[0], ta[ta.len() - 1]);
    let b = Scenario::generate(&cfg, 12).unwrap();
    assert_ne!(a, b);
    assert_ne!(ta, track(&cfg, &b, 20_000, 50));
}

#[test]
fn motion_is_drawn_from_its_own_stream() {
    // The layout (obstacles, target, start) of a moving scenario is that of
    // the static one of the same seed: motion draws nothing from the
    // layout's stream.
    let still = moving_config(4, 0.0, 0.0);
    let moving = moving_config(4, 0.25, 0.5);
    for seed in 0..20 {
        let a = Scenario::generate(&still, seed).unwrap();
        let b = Scenario::generate(&moving, seed).unwrap();
        assert!(!a.has_moving_obstacles());
        assert!(b.has_moving_obstacles());
        let layout = |s: &Scenario| {
            let mut s = s.clone();
            for o in &mut s.obstacles {
                o.velocity = [0.0, 0.0];
                o.yaw_rate = 0.0;
            }
            s
        };
        assert_eq!(layout(&b), a, "seed {seed}");
    }
}

/// Corners of a rectangle.
fn corners(p: &Pose2, h: [f64; 2]) -> [(f64, f64); 4] {
    let (s, c) = p.theta.sin_cos();
    [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].map(|(a, b)| {
        let (x, y) = (a * h[0], b * h[1]);
        (p.x + c * x - s * y, p.y + s * x + c * y)
    })
}

/// Whether two rectangles are separated (an independent separating-axis test).
fn separated(a: &[(f64, f64); 4], b: &[(f64, f64); 4]) -> bool {
    let axes = |r: &[(f64, f64); 4]| {
        [
            (r[1].0 - r[0].0, r[1].1 - r[0].1),
            (r[2].0 - r[1].0, r[2].1 - r[1].1),
        ]
    };
    axes(a).iter().chain(axes(b).iter()).any(|&(ex, ey)| {
        let (nx, ny) = (-ey, ex);
        let proj = |r: &[(f64, f64); 4]| {
            r.iter()
                .map(|&(x, y)| x * nx + y * ny)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        };
        let (a0, a1) = proj(a);
        let (b0, b1) = proj(b);
        a1 < b0 || b1 < a0
    })
}

/// Distance from a point to a rectangle (0 inside).
fn point_distance(p: &Pose2, h: [f64; 2], x: f64, y: f64) -> f64 {
    let (s, c) = p.theta.sin_cos();
    let (dx, dy) = (x - p.x, y - p.y);
    let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
    let qx = (lx.abs() - h[0]).max(0.0);
    let qy = (ly.abs() - h[1]).max(0.0);
    qx.hypot(qy)
}

#[test]
fn obstacles_never_overlap_leave_the_arena_or_cover_the_target() {
    // Crowded and fast, to make many bounces.
    let mut cfg = moving_config(8, 0.6, 1.5);
    cfg.obstacles.min_gap = 0.15;
    let (hx, hy) = (0.5 * cfg.arena.size_x, 0.5 * cfg.arena.size_y);
    let mut bounces = 0;
    for seed in 0..6 {
        let s = Scenario::generate(&cfg, seed).unwrap();
        let keep_out = s.target.radius + cfg.target.clearance;
        let [tx, ty] = s.target.position;
        let h: Vec<[f64; 2]> = s.obstacles.iter().map(|o| o.half_extents).collect();
        let mut m = ObstacleMotion::new(&cfg, &s).unwrap();
        let mut last: Vec<_> = m.velocities().collect();
        for step in 0..30_000 {
            m.step();
            let v: Vec<_> = m.velocities().collect();
            bounces += v.iter().zip(&last).filter(|(a, b)| a != b).count();
            last = v;
            let poses: Vec<Pose2> = m.poses().collect();
            let rects: Vec<_> = poses.iter().zip(&h).map(|(p, h)| corners(p, *h)).collect();
            for (i, r) in rects.iter().enumerate() {
                for &(x, y) in r {
                    assert!(
                        x.abs() <= hx + 1e-12 && y.abs() <= hy + 1e-12,
                        "seed {seed} step {step}: obstacle {i} left the arena at ({x}, {y})"
                    );
                }
                let d = point_distance(&poses[i], h[i], tx, ty);
                assert!(
                    d >= keep_out - 1e-9,
                    "seed {seed} step {step}: obstacle {i} is {d} m from the target"
                );
                for (j, q) in rects.iter().enumerate().skip(i + 1) {
                    assert!(
                        separated(r, q),
                        "seed {seed} step {step}: obstacles {i} and {j} overlap"
                    );
                }
            }
        }
    }
    assert!(bounces > 100, "only {bounces} bounces");
}

#[test]
fn a_still_robot_is_hit_by_an_approaching_obstacle() {
    let cfg = shipped_config();
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let mut o = obstacle(&cfg, [1.0, 0.0], [0.1, 0.1], 0.0);
    o.velocity = [-0.3, 0.0];
    let s = scene(&cfg, vec![o], [-1.5, 1.5], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let mut outcome = None;
    while outcome.is_none() {
        outcome = w.step();
    }
    assert_eq!(outcome, Some(Outcome::Collided));
    // The gap (1.0 - 0.1 - footprint) closed at 0.3 m/s.
    let gap = 1.0 - 0.1 - cfg.robot.footprint_radius;
    assert_close(
        w.elapsed(),
        gap / 0.3,
        2.0 * cfg.physics.dt,
        "time to contact",
    );
    assert_eq!(w.pose(), robot);
    assert!(w.ground_truth().obstacle_clearance <= 0.0);
    // Frozen afterwards: the obstacle stays where it hit.
    let at = w.obstacle_poses().next().unwrap();
    w.advance(100);
    assert_eq!(w.obstacle_poses().next().unwrap(), at);
}

#[test]
fn a_robot_driving_into_a_moving_obstacle_collides() {
    let cfg = shipped_config();
    let robot = Pose2::new(-1.0, 0.0, 0.0);
    let mut o = obstacle(&cfg, [0.5, -1.0], [0.15, 0.15], 0.0);
    o.velocity = [0.0, 0.2]; // crosses the robot's path
    let s = scene(&cfg, vec![o], [1.5, 1.5], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    w.set_twist(0.2, 0.0).unwrap();
    let mut outcome = None;
    while outcome.is_none() {
        outcome = w.step();
    }
    assert_eq!(outcome, Some(Outcome::Collided));
    assert!(w.ground_truth().obstacle_clearance <= 1e-9);
}

#[test]
fn the_ultrasonic_range_shrinks_as_an_obstacle_approaches() {
    let cfg = shipped_config();
    let robot = Pose2::new(-1.2, 0.0, 0.0);
    // A wide box ahead coming toward the robot.
    let mut o = obstacle(&cfg, [1.2, 0.0], [0.1, 0.8], 0.0);
    o.velocity = [-0.25, 0.0];
    let s = scene(&cfg, vec![o], [-1.5, 1.6], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let mut last = f32::INFINITY;
    let mut readings = 0;
    while w.outcome().is_none() {
        let r = w.sense().ultrasonic[LEFT].range;
        if r.is_finite() {
            assert!(r < last, "range {r} after {last} at t = {}", w.elapsed());
            last = r;
            readings += 1;
        }
        w.advance(100);
    }
    assert_eq!(w.outcome(), Some(Outcome::Collided));
    assert!(readings > 50, "{readings}");
    assert!(last < 0.1, "{last}");
}

#[test]
fn the_world_moves_its_obstacles_as_a_replay_does() {
    // What the world does with its obstacles is what ObstacleMotion alone
    // does (figures replay the paths this way): the robot does not change it.
    let cfg = moving_config(4, 0.3, 0.6);
    let s = Scenario::generate(&cfg, 3).unwrap();
    let mut w = World::new(&cfg, s.clone(), 0).unwrap();
    let mut m = ObstacleMotion::new(&cfg, &s).unwrap();
    w.set_twist(0.05, 0.4).unwrap();
    for _ in 0..5_000 {
        if w.step().is_some() {
            break;
        }
        m.step();
        assert!(w.obstacle_poses().eq(m.poses()));
    }
}

#[test]
fn scenario_json_round_trips_with_motion() {
    let cfg = moving_config(3, 0.2, 0.4);
    let s = Scenario::generate(&cfg, 8).unwrap();
    let json = s.to_json();
    assert!(json.contains("\"velocity\"") && json.contains("\"yaw_rate\""));
    let back = Scenario::from_json(&json).unwrap();
    assert_eq!(back, s);
    back.validate(&cfg).unwrap();
    let set = ScenarioSet::generate(&cfg, 20, 3).unwrap();
    assert_eq!(ScenarioSet::from_json(&set.to_json()).unwrap(), set);
    // A replayed scenario moves as the generated one does.
    assert_eq!(track(&cfg, &back, 3000, 100), track(&cfg, &s, 3000, 100));
}

#[test]
fn old_json_without_motion_loads_static() {
    // A scenario file written before obstacles could move.
    let old = r#"{
  "seed": null,
  "obstacles": [
    {
      "center": [0.5, 0.0],
      "half_extents": [0.2, 0.2],
      "yaw": 0.1,
      "colour": { "r": 0.1, "g": 0.3, "b": 0.9, "a": 1.0 }
    }
  ],
  "target": {
    "position": [-1.5, 1.5],
    "radius": 0.1,
    "colour": { "r": 0.9, "g": 0.1, "b": 0.1, "a": 1.0 }
  },
  "start": { "x": -1.5, "y": 0.0, "theta": 0.0 }
}"#;
    let s = Scenario::from_json(old).unwrap();
    let o: &Obstacle = &s.obstacles[0];
    assert_eq!((o.velocity, o.yaw_rate), ([0.0, 0.0], 0.0));
    assert!(!s.has_moving_obstacles());
    let cfg = shipped_config();
    let mut w = World::new(&cfg, s, 0).unwrap();
    let before: Vec<Pose2> = w.obstacle_poses().collect();
    assert_eq!(before, [Pose2::new(0.5, 0.0, 0.1)]);
    w.advance(1000);
    assert!(w.obstacle_poses().eq(before));
}

#[test]
fn moving_obstacles_must_start_clear() {
    let cfg = shipped_config();
    let robot = Pose2::new(-1.5, -1.5, 0.0);
    // Inside the target's clearance disc: fine while static, refused moving.
    let near = obstacle(&cfg, [0.0, 0.3], [0.05, 0.05], 0.0);
    let s = scene(&cfg, vec![near.clone()], [0.0, 0.0], robot);
    s.validate(&cfg).unwrap();
    let mut moving = near;
    moving.yaw_rate = 0.1;
    let e = scene(&cfg, vec![moving], [0.0, 0.0], robot)
        .validate(&cfg)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("scenario.obstacles[0]") && e.contains("clearance"),
        "{e}"
    );
    // Non-finite motion names the field.
    let mut o = obstacle(&cfg, [1.0, 1.0], [0.1, 0.1], 0.0);
    o.velocity = [f64::NAN, 0.0];
    let e = scene(&cfg, vec![o.clone()], [0.0, 0.0], robot)
        .validate(&cfg)
        .unwrap_err()
        .to_string();
    assert!(e.contains("scenario.obstacles[0].velocity[0]"), "{e}");
    // Too fast for the physics step.
    o.velocity = [500.0, 0.0];
    let e = scene(&cfg, vec![o.clone()], [0.0, 0.0], robot)
        .validate(&cfg)
        .unwrap_err()
        .to_string();
    assert!(e.contains("scenario.obstacles[0].velocity"), "{e}");
    // Touching another obstacle.
    o.velocity = [0.1, 0.0];
    let other = obstacle(&cfg, [1.2, 1.0], [0.1, 0.1], 0.0);
    let e = scene(&cfg, vec![o, other], [0.0, 0.0], robot)
        .validate(&cfg)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("must not start touching scenario.obstacles[1]"),
        "{e}"
    );
}
