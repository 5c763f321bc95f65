//! Ultrasonic and colour sensors in hand-built scenes.

mod common;

use common::*;
use snn_nav_world::{LEFT, Pose2, RIGHT, Rgba, SensorMount, World, WorldConfig};

/// Sensor origin and heading in the world for a robot pose.
fn sensor_pose(robot: Pose2, m: &SensorMount) -> (f64, f64, f64) {
    let (s, c) = robot.theta.sin_cos();
    (
        robot.x + c * m.x - s * m.y,
        robot.y + s * m.x + c * m.y,
        robot.theta + m.yaw,
    )
}

/// A wide obstacle whose near face is perpendicular to the sensor axis at
/// `dist` from the sensor origin.
fn wall_ahead(
    cfg: &WorldConfig,
    robot: Pose2,
    m: &SensorMount,
    dist: f64,
    half_depth: f64,
    half_width: f64,
) -> snn_nav_world::Obstacle {
    let (ox, oy, yaw) = sensor_pose(robot, m);
    let d = dist + half_depth;
    obstacle(
        cfg,
        [ox + d * yaw.cos(), oy + d * yaw.sin()],
        [half_depth, half_width],
        yaw,
    )
}

#[test]
fn obstacle_straight_ahead_reads_its_distance() {
    let cfg = shipped_config();
    let robot = Pose2::new(-1.0, 0.2, 0.3);
    for (k, m) in [(LEFT, cfg.ultrasonic.left), (RIGHT, cfg.ultrasonic.right)] {
        for dist in [0.05, 0.3, 0.77, 1.5] {
            let o = wall_ahead(&cfg, robot, &m, dist, 0.1, 0.2);
            let s = scene(&cfg, vec![o], [1.7, -1.7], robot);
            let mut w = World::new(&cfg, s, 0).unwrap();
            let r = w.sense().ultrasonic[k];
            // Odd ray count: the middle ray hits the perpendicular face first.
            assert_close(r.range as f64, dist, 1e-6, "range");
            assert_eq!(r.min_range, cfg.ultrasonic.min_range as f32);
            assert_eq!(r.max_range, cfg.ultrasonic.max_range as f32);
            assert_eq!(r.field_of_view, cfg.ultrasonic.field_of_view as f32);
        }
    }
}

#[test]
fn walls_echo() {
    let cfg = shipped_config();
    // Facing +x from the centre; the left sensor looks 0.4 rad left.
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let s = scene(&cfg, vec![], [-1.5, -1.5], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let r = w.sense();
    let m = cfg.ultrasonic.left;
    let half = 0.5 * cfg.ultrasonic.field_of_view;
    // The nearest of the rays: the one closest to perpendicular to the wall x = 2.
    let n = cfg.ultrasonic.rays;
    let best = (0..n)
        .map(|i| {
            let phi = m.yaw - half + cfg.ultrasonic.field_of_view * i as f64 / (n - 1) as f64;
            (2.0 - m.x) / phi.cos()
        })
        .fold(f64::INFINITY, f64::min);
    assert_close(r.ultrasonic[LEFT].range as f64, best, 1e-6, "wall range");
    assert_eq!(
        r.ultrasonic[LEFT].range, r.ultrasonic[RIGHT].range,
        "symmetric"
    );
}

#[test]
fn nothing_in_range_reads_plus_infinity() {
    let cfg = big_arena(shipped_config(), 20.0);
    // An obstacle just beyond max range straight ahead of the left sensor.
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let o = wall_ahead(
        &cfg,
        robot,
        &cfg.ultrasonic.left,
        cfg.ultrasonic.max_range + 0.01,
        0.2,
        0.5,
    );
    let s = scene(&cfg, vec![o], [-9.0, 9.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let r = w.sense();
    assert_eq!(r.ultrasonic[LEFT].range, f32::INFINITY);
    assert_eq!(r.ultrasonic[RIGHT].range, f32::INFINITY);
}

#[test]
fn obstacle_beside_the_cone_is_not_echoed() {
    let cfg = big_arena(shipped_config(), 20.0);
    let robot = Pose2::new(0.0, 0.0, 0.0);
    // Straight ahead of the robot, between the two sonar cones (±0.4 rad, 15° half-angle).
    let far = 3.0;
    let o = obstacle(&cfg, [far, 0.0], [0.05, 0.1], 0.0);
    let s = scene(&cfg, vec![o], [-9.0, 9.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let r = w.sense();
    assert_eq!(r.ultrasonic[LEFT].range, f32::INFINITY);
    assert_eq!(r.ultrasonic[RIGHT].range, f32::INFINITY);
}

#[test]
fn obstacle_at_the_cone_edge_is_echoed() {
    let cfg = big_arena(shipped_config(), 20.0);
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let m = cfg.ultrasonic.left;
    let (ox, oy, yaw) = sensor_pose(robot, &m);
    // A small post on the cone's left edge ray.
    let edge = yaw + 0.5 * cfg.ultrasonic.field_of_view;
    let d = 1.0;
    let o = obstacle(
        &cfg,
        [ox + d * edge.cos(), oy + d * edge.sin()],
        [0.03, 0.03],
        0.0,
    );
    let s = scene(&cfg, vec![o], [-9.0, 9.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let r = w.sense().ultrasonic[LEFT].range as f64;
    assert!(r.is_finite() && (0.95..1.0).contains(&r), "{r}");
}

#[test]
fn closer_than_min_range_reads_minus_infinity() {
    let mut cfg = shipped_config();
    cfg.ultrasonic.min_range = 0.1;
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let o = wall_ahead(&cfg, robot, &cfg.ultrasonic.left, 0.05, 0.1, 0.2);
    let s = scene(&cfg, vec![o], [1.5, -1.5], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    assert_eq!(w.sense().ultrasonic[LEFT].range, f32::NEG_INFINITY);
}

#[test]
fn ultrasound_ignores_the_target() {
    let cfg = shipped_config();
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let (ox, oy, yaw) = sensor_pose(robot, &cfg.ultrasonic.left);
    let s = scene(
        &cfg,
        vec![],
        [ox + 0.8 * yaw.cos(), oy + 0.8 * yaw.sin()],
        robot,
    );
    let mut w = World::new(&cfg, s, 0).unwrap();
    assert!(w.sense().ultrasonic[LEFT].range > 1.5);
}

/// Colour sensors on the robot axis, looking straight ahead.
fn axial_colour_config() -> WorldConfig {
    let mut cfg = shipped_config();
    let m = SensorMount {
        x: 0.08,
        y: 0.0,
        yaw: 0.0,
    };
    cfg.colour.left = m;
    cfg.colour.right = m;
    cfg
}

#[test]
fn target_straight_ahead_brightens_as_the_robot_approaches() {
    let cfg = axial_colour_config();
    let target = [1.6, 0.0];
    let start = Pose2::new(-1.6, 0.0, 0.0);
    let s = scene(&cfg, vec![], target, start);
    let mut w = World::new(&cfg, s, 0).unwrap();
    w.set_twist(0.2, 0.0).unwrap();
    let mut last = -1.0f32;
    let mut seen = 0;
    while w.outcome().is_none() {
        let r = w.sense();
        for k in [LEFT, RIGHT] {
            let c = r.colour[k];
            let d = target[0] - (w.pose().x + 0.08);
            if d <= cfg.colour.max_range {
                assert_eq!(c.colour, cfg.target.colour);
                let expected = 1.0 - d / cfg.colour.max_range;
                assert_close(c.intensity as f64, expected, 1e-6, "intensity formula");
            } else {
                assert!(!c.sees_something());
            }
        }
        let i = r.colour[LEFT].intensity;
        if i > 0.0 {
            assert!(i > last, "intensity must rise: {i} after {last}");
            last = i;
            seen += 1;
        }
        w.advance(100);
    }
    assert_eq!(w.outcome(), Some(snn_nav_world::Outcome::Reached));
    assert!(seen > 50, "{seen}");
    assert!(last > 0.9);
}

#[test]
fn target_off_axis_is_dimmer_and_on_its_side() {
    let cfg = shipped_config();
    let robot = Pose2::new(-1.0, 0.0, 0.0);
    // Target on the left sensor's axis, 1.5 m away.
    let (ox, oy, yaw) = sensor_pose(robot, &cfg.colour.left);
    let t = [ox + 1.5 * yaw.cos(), oy + 1.5 * yaw.sin()];
    let s = scene(&cfg, vec![], t, robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let r = w.sense();
    assert_eq!(r.colour[LEFT].colour, cfg.target.colour);
    assert_close(
        r.colour[LEFT].intensity as f64,
        1.0 - 1.5 / cfg.colour.max_range,
        1e-6,
        "on axis",
    );
    // The right sensor sees it off-axis (or not at all): dimmer.
    assert!(r.colour[RIGHT].intensity < r.colour[LEFT].intensity);
    // Mirror image: the right sensor wins.
    let s = scene(&cfg, vec![], [t[0], -t[1]], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let r2 = w.sense();
    assert_eq!(r2.colour[RIGHT].intensity, r.colour[LEFT].intensity);
    assert_eq!(r2.colour[LEFT].intensity, r.colour[RIGHT].intensity);
}

#[test]
fn target_behind_the_robot_or_out_of_range_is_not_seen() {
    let cfg = shipped_config();
    let robot = Pose2::new(0.5, 0.0, 0.0);
    let s = scene(&cfg, vec![], [-1.5, 0.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    for c in w.sense().colour {
        assert!(!c.sees_something());
        assert_eq!(c.colour, Rgba::NONE);
        assert_eq!(c.intensity, 0.0);
    }
    let mut cfg = axial_colour_config();
    cfg.colour.max_range = 1.0;
    let s = scene(&cfg, vec![], [1.75, 0.0], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    assert!(!w.sense().colour[LEFT].sees_something());
}

#[test]
fn target_behind_an_obstacle_is_not_seen() {
    let cfg = axial_colour_config();
    let robot = Pose2::new(-1.5, 0.0, 0.0);
    let target = [1.0, 0.05];
    let blocker = obstacle(&cfg, [0.0, 0.0], [0.1, 0.3], 0.0);
    let with = scene(&cfg, vec![blocker.clone()], target, robot);
    let mut w = World::new(&cfg, with, 0).unwrap();
    let r = w.sense();
    for c in r.colour {
        assert_ne!(
            c.colour, cfg.target.colour,
            "occluded target must not be seen"
        );
        assert_eq!(c.colour, cfg.obstacles.colour, "the blocker itself is seen");
    }
    // Without the blocker the target is seen.
    let without = scene(&cfg, vec![], target, robot);
    let mut w = World::new(&cfg, without, 0).unwrap();
    assert_eq!(w.sense().colour[LEFT].colour, cfg.target.colour);
    // A blocker off the line of sight, but nearer and in view, does not hide a
    // more salient target.
    let aside = obstacle(&cfg, [-0.2, 0.8], [0.1, 0.1], 0.0);
    let s = scene(&cfg, vec![aside], [-0.5, 0.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    assert_eq!(w.sense().colour[LEFT].colour, cfg.target.colour);
}

#[test]
fn obstacle_filling_the_view_reports_its_colour() {
    let cfg = shipped_config();
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let o = obstacle(&cfg, [0.15 + 0.08 + 0.1, 0.0], [0.1, 1.0], 0.0);
    let s = scene(&cfg, vec![o], [-1.5, 1.5], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    for c in w.sense().colour {
        assert_eq!(c.colour, cfg.obstacles.colour);
        assert!(c.intensity > 0.85, "{}", c.intensity);
        assert!(c.intensity <= 1.0);
    }
}

#[test]
fn most_salient_object_wins() {
    // The scene's distances are chosen for a 4 m colour range; pin it so the
    // test does not depend on the shipped value.
    let mut cfg = axial_colour_config();
    cfg.colour.max_range = 4.0;
    let robot = Pose2::new(-1.5, 0.0, 0.0);
    // Near obstacle off to the side (not on the line of sight), far target
    // ahead: the obstacle is more salient and is reported.
    let near_side = obstacle(&cfg, [-1.0, 0.1], [0.05, 0.05], 0.0);
    let s = scene(&cfg, vec![near_side], [1.2, 0.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    let c = w.sense().colour[LEFT];
    let target_sal = 1.0 - (1.2 - (-1.5 + 0.08)) / cfg.colour.max_range;
    assert_eq!(c.colour, cfg.obstacles.colour);
    assert!(c.intensity as f64 > target_sal + 0.2, "{}", c.intensity);
    // A close target dead ahead beats a far obstacle.
    let far = obstacle(&cfg, [1.4, 0.3], [0.2, 0.2], 0.0);
    let s = scene(&cfg, vec![far], [-0.9, 0.0], robot);
    let mut w = World::new(&cfg, s, 0).unwrap();
    assert_eq!(w.sense().colour[LEFT].colour, cfg.target.colour);
}

#[test]
fn intensity_is_always_in_unit_interval() {
    let cfg = shipped_config();
    for seed in 0..200 {
        let s = snn_nav_world::Scenario::generate(&cfg, seed).unwrap();
        let mut w = World::new(&cfg, s, seed).unwrap();
        w.set_wheel_speeds(snn_nav_world::WheelSpeeds::new(4.0, 5.0))
            .unwrap();
        for _ in 0..50 {
            let r = w.sense();
            for c in r.colour {
                assert!((0.0..=1.0).contains(&c.intensity));
                assert_eq!(c.sees_something(), c.intensity > 0.0);
            }
            for u in r.ultrasonic {
                assert!(
                    u.range.is_infinite() || (u.range >= u.min_range && u.range < u.max_range),
                    "{u:?}"
                );
            }
            if w.advance(100).is_some() {
                break;
            }
        }
    }
}

#[test]
fn noise_is_seeded_and_centred() {
    let mut cfg = shipped_config();
    cfg.ultrasonic.noise_std = 0.01;
    cfg.colour.intensity_noise_std = 0.02;
    let robot = Pose2::new(0.0, 0.0, 0.0);
    let o = wall_ahead(&cfg, robot, &cfg.ultrasonic.left, 0.5, 0.1, 0.4);
    let s = scene(&cfg, vec![o], [-1.5, 1.5], robot);
    let mut a = World::new(&cfg, s.clone(), 11).unwrap();
    let mut b = World::new(&cfg, s.clone(), 11).unwrap();
    let mut c = World::new(&cfg, s, 12).unwrap();
    let n = 2000;
    let mut sum = 0.0;
    let mut sum2 = 0.0;
    let mut differs = false;
    for _ in 0..n {
        let ra = a.sense();
        assert_eq!(ra, b.sense(), "same seed, same readings");
        differs |= ra != c.sense();
        let x = ra.ultrasonic[LEFT].range as f64;
        sum += x;
        sum2 += x * x;
    }
    assert!(differs, "another seed gives other noise");
    let mean = sum / n as f64;
    let std = (sum2 / n as f64 - mean * mean).sqrt();
    assert_close(mean, 0.5, 4.0 * 0.01 / (n as f64).sqrt(), "noisy mean");
    assert_close(std, 0.01, 0.001, "noise std");
}

#[test]
fn noise_free_sensing_is_repeatable_and_uses_no_randomness() {
    let cfg = shipped_config();
    let s = snn_nav_world::Scenario::generate(&cfg, 5).unwrap();
    let mut a = World::new(&cfg, s.clone(), 1).unwrap();
    let mut b = World::new(&cfg, s, 2).unwrap();
    for _ in 0..10 {
        assert_eq!(a.sense(), b.sense());
    }
}
