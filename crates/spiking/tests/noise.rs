//! The Gaussian noise is a real N(0, 1): moments, Kolmogorov-Smirnov and
//! chi-square tests against the normal CDF with fixed seeds, tail mass,
//! independence of consecutive draws and of streams.

use snn_nav_spiking::rng::{BLOCK, NormalStream};

const N: usize = 1 << 22;

fn samples(seed: u64, stream: u64) -> Vec<f64> {
    let mut s = NormalStream::new(seed, stream);
    let mut v = vec![0.0; N];
    s.fill(&mut v);
    assert_eq!(N % BLOCK, 0);
    v
}

/// Φ on a grid by Simpson integration of the density (error < 1e-12).
fn phi(x: f64) -> f64 {
    let n = 2000;
    let h = x / n as f64;
    let f = |t: f64| (-0.5 * t * t).exp();
    let mut s = f(0.0) + f(x);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    0.5 + s * h / 3.0 / (2.0 * std::f64::consts::PI).sqrt()
}

#[test]
fn moments_match_the_standard_normal() {
    let v = samples(1, 0);
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let skew = v.iter().map(|x| (x - mean).powi(3)).sum::<f64>() / n / var.powf(1.5);
    let kurt = v.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n / (var * var) - 3.0;
    // Standard errors: 1/√n ≈ 4.9e-4, √(2/n) ≈ 6.9e-4, √(6/n) ≈ 1.2e-3, √(24/n) ≈ 2.4e-3.
    assert!(mean.abs() < 2.5e-3, "mean {mean}");
    assert!((var - 1.0).abs() < 3.5e-3, "variance {var}");
    assert!(skew.abs() < 6e-3, "skewness {skew}");
    assert!(kurt.abs() < 1.2e-2, "excess kurtosis {kurt}");
    assert!(v.iter().all(|x| x.is_finite() && x.abs() < 8.5));
}

#[test]
fn kolmogorov_smirnov_and_chi_square_against_the_normal_cdf() {
    let mut v = samples(2, 0);
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    // KS on a grid of 1201 points in [-6, 6] (a lower bound of the exact D,
    // tight at this resolution).
    let mut d: f64 = 0.0;
    let mut idx = 0;
    for k in 0..=1200 {
        let x = -6.0 + k as f64 * 0.01;
        while idx < v.len() && v[idx] <= x {
            idx += 1;
        }
        d = d.max((idx as f64 / n - phi(x)).abs());
    }
    let critical = 1.95 / n.sqrt(); // α = 0.001
    eprintln!("KS D = {d:.2e} (critical {critical:.2e})");
    assert!(d < critical, "KS D = {d}, critical {critical}");
    // Chi-square: 80 bins of width 0.1 in [-4, 4] plus two tails.
    let edges: Vec<f64> = (0..=80).map(|k| -4.0 + k as f64 * 0.1).collect();
    let cdf: Vec<f64> = edges.iter().map(|&x| phi(x)).collect();
    let mut counts = vec![0usize; 82];
    for &x in &v {
        let b = if x < -4.0 {
            0
        } else if x >= 4.0 {
            81
        } else {
            1 + (((x + 4.0) / 0.1) as usize).min(79)
        };
        counts[b] += 1;
    }
    let mut expected = vec![cdf[0]];
    expected.extend(cdf.windows(2).map(|w| w[1] - w[0]));
    expected.push(1.0 - cdf[80]);
    let chi2: f64 = counts
        .iter()
        .zip(&expected)
        .map(|(&c, &p)| (c as f64 - n * p).powi(2) / (n * p))
        .sum();
    // 81 degrees of freedom: the 0.001 critical value is about 124.
    eprintln!("chi-square {chi2:.1} with 81 degrees of freedom");
    assert!(chi2 < 124.0, "chi-square {chi2}");
    // Beyond the ziggurat's tail start r = 4.0388: 5.371e-5 (about 225, sd 15).
    let beyond_r = v.iter().filter(|x| x.abs() > 4.038_849_846_109_505).count();
    assert!(
        (beyond_r as f64 - n * 5.371e-5).abs() < 5.0 * 15.0,
        "beyond r: {beyond_r}"
    );
    // Tail mass beyond 4 sigma: 6.334e-5 (about 266 of 4.2M, sd 16).
    let tails = counts[0] + counts[81];
    assert!(
        (tails as f64 - n * 6.334e-5).abs() < 5.0 * 16.3,
        "tails {tails}"
    );
}

#[test]
fn draws_and_streams_are_uncorrelated() {
    let a = samples(3, 0);
    let b = samples(3, 1);
    let c = samples(4, 0);
    let corr =
        |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>() / x.len() as f64;
    let bound = 5.0 / (N as f64).sqrt();
    for lag in [1usize, 2, 7, 8, 16, 17] {
        let r = corr(&a[..N - lag], &a[lag..]);
        assert!(r.abs() < bound, "lag {lag}: {r}");
    }
    assert!(corr(&a, &b).abs() < bound);
    assert!(corr(&a, &c).abs() < bound);
    // Squares too (Box-Muller pairs share a radius).
    let sq = |x: &[f64]| x.iter().map(|v| v * v - 1.0).collect::<Vec<f64>>();
    let (sa, sb) = (sq(&a), sq(&b));
    for lag in [1usize, 8] {
        let r = corr(&sa[..N - lag], &sa[lag..]) / 2.0;
        assert!(r.abs() < bound, "squares lag {lag}: {r}");
    }
    assert!((corr(&sa, &sb) / 2.0).abs() < bound);
}

#[test]
fn deterministic_from_seed() {
    let mut s1 = NormalStream::new(99, 5);
    let mut s2 = NormalStream::new(99, 5);
    let (mut x, mut y) = (vec![0.0; 64], vec![0.0; 64]);
    s1.fill(&mut x);
    s2.fill_portable(&mut y);
    assert_eq!(
        x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    // A few fixed values, so that a change of the generator is noticed.
    let mut s = NormalStream::new(0, 0);
    let mut z = vec![0.0; BLOCK];
    s.fill(&mut z);
    assert_eq!(
        &z[..4],
        &[
            -0.991021092558757,
            -0.32158982774543043,
            0.25193825279868104,
            0.13780285307146847
        ]
    );
}
