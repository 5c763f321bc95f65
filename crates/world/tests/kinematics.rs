//! Differential-drive motion against closed-form arcs.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::*;
use snn_nav_world::{DiffDrive, Pose2, WheelSpeeds, World, WorldConfig, wrap_angle};

/// A 20 m empty arena, robot at the origin facing +x, target far away.
fn open_world(start: Pose2) -> (WorldConfig, World) {
    let mut cfg = big_arena(shipped_config(), 20.0);
    cfg.episode.timeout = 1000.0;
    let s = scene(&cfg, vec![], [-9.0, -9.0], start);
    let w = World::new(&cfg, s, 0).unwrap();
    (cfg, w)
}

#[test]
fn straight_line() {
    let (cfg, mut w) = open_world(Pose2::new(0.0, 0.0, 0.0));
    w.set_wheel_speeds(WheelSpeeds::new(5.0, 5.0)).unwrap();
    assert_eq!(w.advance(2000), None);
    let v = 5.0 * cfg.robot.wheel_radius;
    let p = w.pose();
    assert_close(p.x, 2.0 * v, 1e-12, "x");
    assert_eq!(p.y, 0.0);
    assert_eq!(p.theta, 0.0);
    assert_close(w.stats().path_length, 2.0 * v, 1e-12, "path length");
    assert_eq!(w.body_twist(), (v, 0.0));
}

#[test]
fn straight_line_at_an_angle() {
    let th = 2.5;
    let (cfg, mut w) = open_world(Pose2::new(1.0, -1.0, th));
    w.set_wheel_speeds(WheelSpeeds::new(-3.0, -3.0)).unwrap();
    w.advance(1500);
    let d = -3.0 * cfg.robot.wheel_radius * 1.5;
    let p = w.pose();
    assert_close(p.x, 1.0 + d * th.cos(), 1e-12, "x");
    assert_close(p.y, -1.0 + d * th.sin(), 1e-12, "y");
    assert_close(p.theta, th, 1e-15, "theta");
    assert_close(
        w.stats().path_length,
        d.abs(),
        1e-12,
        "path length (reversing counts)",
    );
}

#[test]
fn pure_rotation() {
    let (cfg, mut w) = open_world(Pose2::new(0.5, 0.25, 0.0));
    w.set_wheel_speeds(WheelSpeeds::new(-4.0, 4.0)).unwrap();
    let omega = 8.0 * cfg.robot.wheel_radius / cfg.robot.axle_length;
    assert_eq!(w.body_twist(), (0.0, omega));
    for k in 1..=10 {
        w.advance(1000);
        let p = w.pose();
        assert_eq!(
            (p.x, p.y),
            (0.5, 0.25),
            "rotation on the spot does not translate"
        );
        assert_close(p.theta, wrap_angle(omega * k as f64), 1e-9, "theta");
        assert!(p.theta > -PI && p.theta <= PI);
    }
    assert_eq!(w.stats().path_length, 0.0);
}

#[test]
fn quarter_circle_of_known_radius() {
    let (cfg, mut w) = open_world(Pose2::new(0.0, 0.0, 0.0));
    let r = cfg.robot.wheel_radius;
    let b = cfg.robot.axle_length;
    // Quarter turn in exactly 2 s: omega = pi/4 rad/s.
    let omega = FRAC_PI_2 / 2.0;
    let left = 1.0;
    let right = left + omega * b / r;
    let rep = w.set_wheel_speeds(WheelSpeeds::new(left, right)).unwrap();
    assert!(!rep.clamped);
    let (v, om) = w.body_twist();
    assert_close(om, omega, 1e-15, "omega");
    let radius = v / omega;
    assert_close(
        radius,
        0.5 * b * (left + right) / (right - left),
        1e-12,
        "radius",
    );
    w.advance(2000);
    let p = w.pose();
    // Left turn from the origin facing +x: centre at (0, R), end at (R, R) facing +y.
    assert_close(p.x, radius, 1e-9, "x");
    assert_close(p.y, radius, 1e-9, "y");
    assert_close(p.theta, FRAC_PI_2, 1e-9, "theta");
    assert_close(
        w.stats().path_length,
        radius * FRAC_PI_2,
        1e-9,
        "arc length",
    );
    assert_close(w.elapsed(), 2.0, 1e-12, "elapsed");
}

#[test]
fn full_circles_return_to_start() {
    let (cfg, mut w) = open_world(Pose2::new(0.0, 0.0, 0.3));
    let r = cfg.robot.wheel_radius;
    let b = cfg.robot.axle_length;
    let omega = -2.0 * PI / 8.0; // one clockwise circle in 8 s
    let right = 2.0;
    let left = right - omega * b / r;
    let rep = w.set_wheel_speeds(WheelSpeeds::new(left, right)).unwrap();
    assert!(!rep.clamped);
    w.advance(80_000); // 10 circles
    let p = w.pose();
    assert_close(p.x, 0.0, 1e-9, "x");
    assert_close(p.y, 0.0, 1e-9, "y");
    assert_close(p.theta, 0.3, 1e-9, "theta");
}

#[test]
fn many_small_steps_match_one_exact_step() {
    let (cfg, mut w) = open_world(Pose2::new(0.2, -0.1, -1.0));
    let drive = DiffDrive::of(&cfg.robot);
    let wheels = WheelSpeeds::new(6.0, 2.5);
    w.set_wheel_speeds(wheels).unwrap();
    w.advance(3000);
    let exact = drive.integrate(Pose2::new(0.2, -0.1, -1.0), wheels, 3.0);
    let p = w.pose();
    assert_close(p.x, exact.x, 1e-9, "x");
    assert_close(p.y, exact.y, 1e-9, "y");
    assert_close(p.theta, exact.theta, 1e-9, "theta");

    // The pure integrator composes too.
    let mut q = Pose2::new(0.2, -0.1, -1.0);
    for _ in 0..3000 {
        q = drive.integrate(q, wheels, 0.001);
    }
    assert_close(q.x, exact.x, 1e-9, "x (composed)");
    assert_close(q.y, exact.y, 1e-9, "y (composed)");
    assert_close(q.theta, exact.theta, 1e-9, "theta (composed)");
}

#[test]
fn nearly_straight_motion_is_stable() {
    let drive = DiffDrive {
        wheel_radius: 0.033,
        axle_length: 0.16,
    };
    for eps in [0.0, 1e-15, 1e-12, 1e-9, 1e-6] {
        let w = WheelSpeeds::new(5.0, 5.0 + eps);
        let p = drive.integrate(Pose2::default(), w, 1.0);
        assert!(p.is_finite(), "{eps}: {p:?}");
        assert_close(p.x, 0.165, 1e-6, "x");
        assert!(p.y.abs() < 1e-6);
    }
}

#[test]
fn twist_and_wheel_speeds_are_inverse() {
    let drive = DiffDrive {
        wheel_radius: 0.033,
        axle_length: 0.16,
    };
    let w = drive.wheel_speeds(0.1, -0.7);
    let (v, om) = drive.body_twist(w);
    assert_close(v, 0.1, 1e-15, "v");
    assert_close(om, -0.7, 1e-15, "omega");
}

#[test]
fn elapsed_is_integer_steps_times_dt() {
    let (_, mut w) = open_world(Pose2::default());
    for _ in 0..123 {
        w.advance(1000);
    }
    assert_eq!(w.steps(), 123_000);
    assert_eq!(w.elapsed(), 123_000.0 * 0.001);
    assert_eq!(w.stats().elapsed, w.elapsed());
}
