//! Episode outcomes: collision, reaching the target, timeout; and commands.

mod common;

use common::*;
use snn_nav_world::{CommandError, Outcome, Pose2, WheelSpeeds, World};

#[test]
fn driving_into_an_obstacle_collides_at_first_contact() {
    let cfg = shipped_config();
    let face = 0.5;
    let o = obstacle(&cfg, [face + 0.2, 0.0], [0.2, 0.3], 0.0);
    let s = scene(&cfg, vec![o], [-1.5, 1.5], Pose2::new(-0.2, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    w.set_wheel_speeds(WheelSpeeds::new(6.0, 6.0)).unwrap();
    let mut last_clear = f64::INFINITY;
    let outcome = loop {
        if let Some(o) = w.step() {
            break o;
        }
        let gt = w.ground_truth();
        assert!(gt.obstacle_clearance > 0.0);
        assert!(gt.obstacle_clearance < last_clear);
        last_clear = gt.obstacle_clearance;
    };
    assert_eq!(outcome, Outcome::Collided);
    let step = 6.0 * cfg.robot.wheel_radius * cfg.physics.dt;
    let x = w.pose().x;
    let r = cfg.robot.footprint_radius;
    assert!(
        x + r >= face && x + r < face + step + 1e-12,
        "first contact: x = {x}"
    );
    assert!(w.ground_truth().obstacle_clearance <= 0.0);
    // Frozen: stopped, no motion, no time.
    let (pose, steps) = (w.pose(), w.steps());
    assert_eq!(w.wheel_speeds(), WheelSpeeds::ZERO);
    assert_eq!(w.advance(1000), Some(Outcome::Collided));
    assert_eq!(w.step(), Some(Outcome::Collided));
    assert_eq!((w.pose(), w.steps()), (pose, steps));
    // Commands are checked but not applied.
    let rep = w.set_wheel_speeds(WheelSpeeds::new(1.0, 1.0)).unwrap();
    assert_eq!(rep.applied, WheelSpeeds::ZERO);
    w.advance(10);
    assert_eq!(w.pose(), pose);
    let st = w.stats();
    assert_eq!(st.outcome, Some(Outcome::Collided));
    assert_close(st.path_length, x + 0.2, 1e-9, "path length");
    assert_eq!(st.elapsed, w.elapsed());
}

#[test]
fn rotated_obstacle_corner_collides() {
    let cfg = shipped_config();
    // A square rotated 45°, its corner pointing at the robot along y = 0.
    let h = 0.2;
    let corner = 0.6;
    let o = obstacle(
        &cfg,
        [corner + h * 2f64.sqrt(), 0.0],
        [h, h],
        std::f64::consts::FRAC_PI_4,
    );
    let s = scene(&cfg, vec![o], [-1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    w.set_twist(0.2, 0.0).unwrap();
    assert_eq!(w.advance(100_000), Some(Outcome::Collided));
    let x = w.pose().x + cfg.robot.footprint_radius;
    assert!((corner..corner + 0.001).contains(&x), "{x}");
}

#[test]
fn driving_into_a_wall_collides() {
    let cfg = shipped_config();
    for (theta, axis) in [
        (0.0, 0),
        (std::f64::consts::FRAC_PI_2, 1),
        (std::f64::consts::PI, 0),
        (-1.0, 1),
    ] {
        let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, -0.5, theta));
        let mut w = World::new(&cfg, s, 0).unwrap();
        w.set_twist(0.2, 0.0).unwrap();
        assert_eq!(
            w.advance(1_000_000),
            Some(Outcome::Collided),
            "theta {theta}"
        );
        let p = w.pose();
        let c = if axis == 0 { p.x } else { p.y };
        let wall = 0.5
            * if axis == 0 {
                cfg.arena.size_x
            } else {
                cfg.arena.size_y
            };
        assert!(c.abs() + cfg.robot.footprint_radius >= wall, "{p:?}");
        assert!(c.abs() + cfg.robot.footprint_radius < wall + 0.001, "{p:?}");
        assert!(w.ground_truth().obstacle_clearance <= 0.0);
    }
}

#[test]
fn driving_to_the_target_reaches_it() {
    let cfg = shipped_config();
    let s = scene(
        &cfg,
        vec![],
        [1.0, 1.0],
        Pose2::new(-1.0, -1.0, std::f64::consts::FRAC_PI_4),
    );
    let mut w = World::new(&cfg, s, 0).unwrap();
    let gt = w.ground_truth();
    assert_close(gt.target_distance, 8f64.sqrt(), 1e-12, "distance");
    assert_close(gt.target_bearing, 0.0, 1e-12, "bearing");
    w.set_twist(0.15, 0.0).unwrap();
    assert_eq!(w.advance(1_000_000), Some(Outcome::Reached));
    let gt = w.ground_truth();
    assert!(gt.target_distance <= cfg.episode.target_reached_distance);
    assert!(
        gt.target_distance > cfg.episode.target_reached_distance - 0.15 * cfg.physics.dt - 1e-12
    );
    let st = w.stats();
    assert_close(
        st.straight_line_distance,
        8f64.sqrt(),
        1e-12,
        "straight line",
    );
    assert_close(
        st.path_length,
        8f64.sqrt() - gt.target_distance,
        1e-9,
        "path",
    );
    assert_eq!(w.step(), Some(Outcome::Reached));
    assert!(Outcome::Reached.is_success());
}

#[test]
fn target_bearing_is_ccw_positive_in_the_robot_frame() {
    let cfg = shipped_config();
    let s = scene(&cfg, vec![], [0.0, 1.0], Pose2::new(0.0, 0.0, 0.0));
    let w = World::new(&cfg, s, 0).unwrap();
    assert_close(
        w.ground_truth().target_bearing,
        std::f64::consts::FRAC_PI_2,
        1e-12,
        "left",
    );
    let s = scene(&cfg, vec![], [-1.0, -0.000001], Pose2::new(0.0, 0.0, 0.0));
    let w = World::new(&cfg, s, 0).unwrap();
    assert!(
        w.ground_truth().target_bearing < -3.0,
        "behind, slightly right"
    );
}

#[test]
fn clearance_is_footprint_to_nearest_surface() {
    let cfg = shipped_config();
    let o = obstacle(&cfg, [1.0, 0.0], [0.2, 0.2], 0.0);
    let s = scene(&cfg, vec![o], [-1.5, 1.5], Pose2::new(0.3, 0.0, 0.0));
    let w = World::new(&cfg, s, 0).unwrap();
    assert_close(
        w.ground_truth().obstacle_clearance,
        0.8 - 0.3 - cfg.robot.footprint_radius,
        1e-12,
        "clearance",
    );
    let s = scene(&cfg, vec![], [-1.5, 1.5], Pose2::new(1.5, 0.0, 0.0));
    let w = World::new(&cfg, s, 0).unwrap();
    assert_close(
        w.ground_truth().obstacle_clearance,
        0.5 - cfg.robot.footprint_radius,
        1e-12,
        "wall",
    );
}

#[test]
fn standing_still_times_out_exactly() {
    let mut cfg = shipped_config();
    cfg.episode.timeout = 2.5;
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    assert_eq!(w.advance(2499), None);
    assert_eq!(w.outcome(), None);
    assert_eq!(w.step(), Some(Outcome::TimedOut));
    assert_eq!(w.steps(), 2500);
    assert_close(w.elapsed(), 2.5, 1e-12, "elapsed");
    assert_eq!(w.advance(10), Some(Outcome::TimedOut));
    assert_eq!(w.steps(), 2500);
}

#[test]
fn a_new_timeout_holds_for_this_episode_and_later_ones() {
    let cfg = shipped_config();
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s.clone(), 0).unwrap();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-6] {
        let e = w.set_timeout(bad).unwrap_err().to_string();
        assert!(e.contains("episode.timeout"), "{bad}: {e}");
    }
    assert_eq!(
        w.config().episode.timeout,
        cfg.episode.timeout,
        "unchanged on error"
    );
    w.set_timeout(1.5).unwrap();
    assert_eq!(w.advance(1499), None);
    assert_eq!(w.step(), Some(Outcome::TimedOut));
    w.reset(s, 1).unwrap();
    assert_eq!(w.advance(u32::MAX), Some(Outcome::TimedOut));
    assert_eq!(w.steps(), 1500);
    assert_eq!(w.config().episode.timeout, 1.5);
}

#[test]
fn circling_times_out() {
    let mut cfg = shipped_config();
    cfg.episode.timeout = 5.0;
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    w.set_wheel_speeds(WheelSpeeds::new(2.0, 4.0)).unwrap();
    assert_eq!(w.advance(u32::MAX), Some(Outcome::TimedOut));
    assert_eq!(w.steps(), 5000);
}

#[test]
fn reset_starts_a_fresh_episode() {
    let cfg = shipped_config();
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s.clone(), 0).unwrap();
    w.set_twist(0.2, 0.0).unwrap();
    assert_eq!(w.advance(1_000_000), Some(Outcome::Collided));
    let s2 = snn_nav_world::Scenario::generate(&cfg, 3).unwrap();
    w.reset(s2.clone(), 0).unwrap();
    let fresh = World::new(&cfg, s2, 0).unwrap();
    assert_eq!(w.outcome(), None);
    assert_eq!(w.steps(), 0);
    assert_eq!(w.pose(), fresh.pose());
    assert_eq!(w.wheel_speeds(), WheelSpeeds::ZERO);
    assert_eq!(w.stats(), fresh.stats());
    // An invalid scenario is refused and leaves the world as it was.
    let mut bad = s;
    bad.start.x = f64::NAN;
    assert!(w.reset(bad, 0).is_err());
    assert_eq!(w.pose(), fresh.pose());
}

#[test]
fn non_finite_wheel_speeds_are_refused_and_stop_the_robot() {
    let cfg = shipped_config();
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        w.set_wheel_speeds(WheelSpeeds::new(3.0, 3.0)).unwrap();
        let e = w.set_wheel_speeds(WheelSpeeds::new(1.0, bad)).unwrap_err();
        assert!(
            matches!(e, CommandError::NonFinite { field: "right", .. }),
            "{e}"
        );
        assert!(e.to_string().starts_with("right must be finite"), "{e}");
        assert_eq!(w.wheel_speeds(), WheelSpeeds::ZERO);
        let e = w.set_wheel_speeds(WheelSpeeds::new(bad, 1.0)).unwrap_err();
        assert!(matches!(e, CommandError::NonFinite { field: "left", .. }));
        w.set_twist(0.1, 0.0).unwrap();
        let e = w.set_twist(bad, 0.0).unwrap_err();
        assert!(matches!(
            e,
            CommandError::NonFinite {
                field: "linear",
                ..
            }
        ));
        assert_eq!(w.body_twist(), (0.0, 0.0));
        let e = w.set_twist(0.0, bad).unwrap_err();
        assert!(matches!(
            e,
            CommandError::NonFinite {
                field: "angular",
                ..
            }
        ));
        let p = w.pose();
        w.advance(100);
        assert_eq!(w.pose(), p, "stopped");
    }
}

#[test]
fn absurd_wheel_speeds_are_clamped_keeping_their_ratio() {
    let cfg = shipped_config();
    let max = cfg.robot.max_wheel_speed;
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    let rep = w.set_wheel_speeds(WheelSpeeds::new(3.0, 6.0)).unwrap();
    assert!(!rep.clamped);
    assert_eq!(rep.applied, WheelSpeeds::new(3.0, 6.0));
    for (l, r) in [
        (1e6, 5e5),
        (-20.0, 10.0),
        (1e308, -1e308),
        (f64::MAX, 0.0),
        (7.0, 7.0),
    ] {
        let rep = w.set_wheel_speeds(WheelSpeeds::new(l, r)).unwrap();
        assert!(rep.clamped, "{l} {r}");
        let a = w.wheel_speeds();
        assert_eq!(a, rep.applied);
        assert!(a.left.abs() <= max && a.right.abs() <= max);
        assert_close(
            a.left.abs().max(a.right.abs()),
            max,
            1e-12,
            "faster wheel at the limit",
        );
        let m = l.abs().max(r.abs());
        assert_close(a.left * (r / m), a.right * (l / m), 1e-9, "ratio");
    }
}

#[test]
fn absurd_twists_are_clamped_keeping_the_turning_radius() {
    let cfg = shipped_config();
    let max = cfg.robot.max_wheel_speed;
    let s = scene(&cfg, vec![], [1.5, 1.5], Pose2::new(0.0, 0.0, 0.0));
    let mut w = World::new(&cfg, s, 0).unwrap();
    let rep = w.set_twist(0.1, 0.5).unwrap();
    assert!(!rep.clamped);
    let (v, om) = w.body_twist();
    assert_close(v, 0.1, 1e-12, "v");
    assert_close(om, 0.5, 1e-12, "omega");
    for (lin, ang) in [
        (1.0, 0.5),
        (-3.0, 0.0),
        (0.0, 40.0),
        (1e308, 1e308),
        (-f64::MAX, 1.0),
    ] {
        let rep = w.set_twist(lin, ang).unwrap();
        assert!(rep.clamped);
        let a = w.wheel_speeds();
        assert!(a.left.is_finite() && a.right.is_finite());
        assert_close(a.left.abs().max(a.right.abs()), max, 1e-9, "at the limit");
        let (v, om) = w.body_twist();
        // Same direction of travel and ratio v/omega.
        if lin != 0.0 {
            assert_eq!(v.signum(), lin.signum());
        }
        if ang != 0.0 && lin.is_finite() && lin.abs() < 1e300 {
            assert_close(v / om, lin / ang, 1e-9, "turning radius");
        }
    }
}

/// Step by step over many scenarios and commands: no outcome while clear and
/// out of reach, and an outcome exactly when contact or reach first happens.
#[test]
fn outcomes_happen_exactly_at_first_contact_or_reach() {
    use rand::{Rng, SeedableRng};
    let cfg = shipped_config();
    let reach = cfg.episode.target_reached_distance;
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
    let mut outcomes = [0usize; 3];
    for seed in 0..60 {
        let s = snn_nav_world::Scenario::generate(&cfg, seed).unwrap();
        let mut w = World::new(&cfg, s, 0).unwrap();
        'episode: for _ in 0..400 {
            let max = cfg.robot.max_wheel_speed;
            let cmd = WheelSpeeds::new(
                rng.random_range(-0.3 * max..max),
                rng.random_range(-0.3 * max..max),
            );
            w.set_wheel_speeds(cmd).unwrap();
            for _ in 0..rng.random_range(1..200) {
                let o = w.step();
                let gt = w.ground_truth();
                // Touching is contact; allow rounding at exact touch.
                let contact = gt.obstacle_clearance <= 1e-12;
                let reached = gt.target_distance <= reach + 1e-12;
                match o {
                    None => {
                        assert!(
                            gt.obstacle_clearance > -1e-12,
                            "seed {seed}: missed contact {gt:?}"
                        );
                        assert!(
                            gt.target_distance > reach - 1e-12,
                            "seed {seed}: missed reach {gt:?}"
                        );
                    }
                    Some(Outcome::Collided) => {
                        assert!(contact, "seed {seed}: {gt:?}");
                        outcomes[0] += 1;
                        break 'episode;
                    }
                    Some(Outcome::Reached) => {
                        assert!(reached, "seed {seed}: {gt:?}");
                        outcomes[1] += 1;
                        break 'episode;
                    }
                    Some(Outcome::TimedOut) => {
                        outcomes[2] += 1;
                        break 'episode;
                    }
                }
            }
        }
    }
    assert!(outcomes[0] > 10, "{outcomes:?}");
}
