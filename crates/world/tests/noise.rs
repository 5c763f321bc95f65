//! The sensor noise model: statistics of many readings against the
//! configured noise, miss rates and the REP-117 limits.

mod common;

use common::*;
use snn_nav_world::{LEFT, Pose2, RIGHT, SensorMount, World, WorldConfig};

/// Readings per statistic.
const N: usize = 20_000;

/// A robot in the open, a wide box whose face is perpendicular to the left
/// ultrasonic sensor's axis at `dist` from it: the exact reading is `dist`
/// (the middle ray hits first).
fn facing_box(cfg: &WorldConfig, dist: f64) -> World {
    let robot = Pose2::new(-1.0, -0.5, 0.2);
    let m: SensorMount = cfg.ultrasonic.left;
    let (s, c) = robot.theta.sin_cos();
    let (ox, oy) = (robot.x + c * m.x - s * m.y, robot.y + s * m.x + c * m.y);
    let yaw = robot.theta + m.yaw;
    let d = dist + 0.1;
    let o = obstacle(
        cfg,
        [ox + d * yaw.cos(), oy + d * yaw.sin()],
        [0.1, 0.4],
        yaw,
    );
    World::new(cfg, scene(cfg, vec![o], [1.6, 1.6], robot), 17).unwrap()
}

fn ranges(w: &mut World, k: usize) -> Vec<f64> {
    (0..N)
        .map(|_| f64::from(w.sense().ultrasonic[k].range))
        .collect()
}

/// Binomial tolerance: 4.5 standard deviations of a rate over `n` draws.
fn binomial_tol(p: f64, n: usize) -> f64 {
    4.5 * (p * (1.0 - p) / n as f64).sqrt()
}

#[test]
fn range_noise_has_the_configured_mean_and_std() {
    let mut cfg = shipped_config();
    cfg.ultrasonic.noise_std = 0.01;
    cfg.ultrasonic.noise_fraction = 0.005;
    for dist in [0.5, 1.0, 2.5] {
        let exact = f64::from(facing_box(&shipped_config(), dist).sense().ultrasonic[LEFT].range);
        assert_close(exact, dist, 1e-6, "exact reading");
        let r = ranges(&mut facing_box(&cfg, dist), LEFT);
        assert!(r.iter().all(|v| v.is_finite()));
        let want_std = 0.01 + 0.005 * exact;
        let mean = r.iter().sum::<f64>() / N as f64;
        let var = r.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (N - 1) as f64;
        let std = var.sqrt();
        // Mean within 4.5 standard errors; std within 4 % (its standard
        // error is std / sqrt(2N), 0.5 %), plus the f32 rounding.
        assert_close(mean, exact, 4.5 * want_std / (N as f64).sqrt(), "mean");
        assert_close(std, want_std, 0.04 * want_std, "std");
    }
}

#[test]
fn missed_echoes_read_plus_infinity_at_the_configured_rate() {
    let mut cfg = shipped_config();
    cfg.ultrasonic.noise_std = 0.01;
    for p in [0.02, 0.1, 0.5] {
        cfg.ultrasonic.miss_probability = p;
        let r = ranges(&mut facing_box(&cfg, 1.0), LEFT);
        let missed = r.iter().filter(|v| **v == f64::INFINITY).count();
        let rate = missed as f64 / N as f64;
        assert_close(rate, p, binomial_tol(p, N), "miss rate");
        // The others are echoes.
        assert!(
            r.iter()
                .filter(|v| v.is_finite())
                .all(|v| (v - 1.0).abs() < 0.1)
        );
    }
    cfg.ultrasonic.miss_probability = 1.0;
    let r = ranges(&mut facing_box(&cfg, 1.0), LEFT);
    assert!(r.iter().all(|v| *v == f64::INFINITY));
}

#[test]
fn readings_below_min_range_read_minus_infinity() {
    // Exact: an echo nearer than min_range is -inf.
    let mut cfg = shipped_config();
    cfg.ultrasonic.min_range = 0.3;
    let mut w = facing_box(&cfg, 0.2);
    assert_eq!(w.sense().ultrasonic[LEFT].range, f32::NEG_INFINITY);
    // Noisy: the noise that takes a reading below min_range makes it -inf;
    // at one std above min_range that is Phi(-1) of the readings.
    cfg.ultrasonic.noise_std = 0.05;
    let r = ranges(&mut facing_box(&cfg, 0.35), LEFT);
    let near = r.iter().filter(|v| **v == f64::NEG_INFINITY).count() as f64 / N as f64;
    let phi_minus_1 = 0.158_655_253_931_457;
    assert_close(near, phi_minus_1, binomial_tol(phi_minus_1, N), "-inf rate");
    assert!(
        r.iter()
            .filter(|v| v.is_finite())
            .all(|v| *v >= cfg.ultrasonic.min_range - 1e-6)
    );
}

#[test]
fn colour_detections_are_lost_at_the_configured_rate() {
    let mut cfg = shipped_config();
    // The target straight ahead, nothing else.
    let robot = Pose2::new(-1.0, 0.0, 0.0);
    let exact = {
        let mut w = World::new(&cfg, scene(&cfg, vec![], [0.5, 0.0], robot), 3).unwrap();
        w.sense().colour
    };
    assert!(exact[LEFT].sees_something() && exact[RIGHT].sees_something());
    let p = 0.2;
    cfg.colour.miss_probability = p;
    cfg.colour.intensity_noise_std = 0.02;
    let mut w = World::new(&cfg, scene(&cfg, vec![], [0.5, 0.0], robot), 3).unwrap();
    let mut lost = [0usize; 2];
    let mut sum = [0.0f64; 2];
    for _ in 0..N {
        let c = w.sense().colour;
        for k in [LEFT, RIGHT] {
            if c[k].sees_something() {
                assert_eq!(c[k].colour, exact[k].colour);
                sum[k] += f64::from(c[k].intensity);
            } else {
                // Nothing seen is what the sensor reports with nothing in view.
                assert_eq!(c[k].intensity, 0.0);
                lost[k] += 1;
            }
        }
    }
    for k in [LEFT, RIGHT] {
        let rate = lost[k] as f64 / N as f64;
        assert_close(rate, p, binomial_tol(p, N), "lost-detection rate");
        let mean = sum[k] / (N - lost[k]) as f64;
        assert_close(
            mean,
            f64::from(exact[k].intensity),
            4.5 * 0.02 / ((N - lost[k]) as f64).sqrt() + 1e-6,
            "mean intensity",
        );
    }
}

#[test]
fn noisy_readings_are_reproducible_from_the_noise_seed() {
    let mut cfg = shipped_config();
    cfg.ultrasonic.noise_std = 0.01;
    cfg.ultrasonic.noise_fraction = 0.005;
    cfg.ultrasonic.miss_probability = 0.1;
    cfg.colour.intensity_noise_std = 0.02;
    cfg.colour.miss_probability = 0.1;
    let run = |seed: u64| {
        let mut w = facing_box(&cfg, 1.0);
        w.reset(w.scenario().clone(), seed).unwrap();
        (0..200).map(|_| w.sense()).collect::<Vec<_>>()
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn noise_off_reads_exactly() {
    // All noise terms 0 (the shipped config): every reading is the exact one.
    let cfg = shipped_config();
    let mut w = facing_box(&cfg, 1.0);
    let first = w.sense();
    for _ in 0..100 {
        assert_eq!(w.sense(), first);
    }
}
