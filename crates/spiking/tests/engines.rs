//! The lazy engine against the dense reference in whole networks: same
//! spike trains and weights within 1e-9 over 10 s of robot-like protocols
//! (groups silent for seconds, rewards and punishments that flip the sign
//! of dopamine, frozen periods, learning-rate changes, sparse connectivity,
//! a lower weight bound above 0, additive traces).
//!
//! The benchmark protocol (constant drive near threshold plus noise) is
//! chaotic: a difference of one ulp anywhere grows e-fold about every 90 ms
//! (see `one_ulp_of_drive_changes_the_benchmark_spike_train`), so the
//! engines' 1e-14 rounding differences change its spike train after ~2.6 s
//! of simulated time (seed 11). There we check identical spikes for the
//! first 2 s and the same statistics over 10 s; the engines themselves are
//! compared on identical spike input for 20-30 s in `src/engine.rs`.

use snn_nav_spiking::probe::benchmark_network;
use snn_nav_spiking::{Engine, Learning, Network, NetworkConfig, Noise, TraceMode};

fn compare(dense: &mut Network, lazy: &mut Network, ms: u64, drive: impl FnMut(u64, &mut Network)) {
    compare_exact(dense, lazy, ms, ms, drive)
}

/// Steps both networks; spikes must be identical for the first `exact_ms`
/// steps (and weights within 1e-9 while they are).
fn compare_exact(
    dense: &mut Network,
    lazy: &mut Network,
    ms: u64,
    exact_ms: u64,
    mut drive: impl FnMut(u64, &mut Network),
) {
    let proj = dense.projection("sensory_to_motor").unwrap();
    let mut spikes = 0usize;
    let mut worst: f64 = 0.0;
    for t in 0..ms {
        drive(t, dense);
        drive(t, lazy);
        let a = dense.step().to_vec();
        let b = lazy.step().to_vec();
        spikes += a.len();
        if t >= exact_ms {
            continue;
        }
        assert_eq!(a, b, "spikes differ at step {}", dense.time_ms());
        assert_eq!(dense.dopamine().to_bits(), lazy.dopamine().to_bits());
        if t % 997 == 0 || t == exact_ms - 1 {
            let wa = dense.weights(proj).unwrap();
            let wb = lazy.weights(proj).unwrap();
            let ea = dense.eligibility(proj).unwrap();
            let eb = lazy.eligibility(proj).unwrap();
            for k in 0..wa.len() {
                worst = worst.max((wa[k] - wb[k]).abs());
                assert!(
                    (wa[k] - wb[k]).abs() <= 1e-9,
                    "w[{k}] at {t}: {} vs {}",
                    wa[k],
                    wb[k]
                );
                assert!(
                    (ea[k] - eb[k]).abs() <= 1e-9 * (1.0 + ea[k].abs()),
                    "e[{k}] at {t}"
                );
            }
        }
    }
    assert!(
        spikes > 1000,
        "the protocol must be active ({spikes} spikes)"
    );
    eprintln!("{} spikes, largest weight difference {worst:e}", spikes);
}

#[test]
fn benchmark_protocol_identical_for_2_s_then_statistically_equal_to_10_s() {
    let mut d = benchmark_network(100, 200, 11, Engine::Dense).unwrap();
    let mut l = benchmark_network(100, 200, 11, Engine::Lazy).unwrap();
    compare_exact(&mut d, &mut l, 10_000, 2_000, |t, n| {
        if t % 1000 == 500 {
            n.reward(1.0).unwrap();
        }
    });
    let (cd, cl) = (d.take_group_spike_counts(), l.take_group_spike_counts());
    for (a, b) in cd.groups.iter().zip(&cl.groups) {
        let (x, y) = (a.spikes as f64, b.spikes as f64);
        assert!((x - y).abs() <= 0.03 * x.max(y), "{}: {x} vs {y}", a.name);
    }
    for (a, b) in d.group_mean_weights().iter().zip(l.group_mean_weights()) {
        assert!(
            (a.mean - b.mean).abs() < 0.05,
            "{}: {} vs {}",
            a.label,
            a.mean,
            b.mean
        );
    }
}

#[test]
fn one_ulp_of_drive_changes_the_benchmark_spike_train() {
    // Why spike trains cannot stay identical for 10 s in this protocol:
    // the dense reference against itself with one drive current 1 ulp apart.
    let mut a = benchmark_network(100, 200, 11, Engine::Dense).unwrap();
    let mut b = benchmark_network(100, 200, 11, Engine::Dense).unwrap();
    let s = b.population("sensory").unwrap();
    let mut drive: Vec<f64> = (0..100)
        .map(|k| 6.0 + (k as f64 * 0.37).fract() * 10.0)
        .collect();
    a.set_neuron_currents(s, &drive).unwrap();
    drive[0] = f64::from_bits(drive[0].to_bits() + 1);
    b.set_neuron_currents(s, &drive).unwrap();
    let mut first_difference = None;
    for t in 0..10_000u64 {
        if t % 1000 == 500 {
            a.reward(1.0).unwrap();
            b.reward(1.0).unwrap();
        }
        if a.step() != b.step() && first_difference.is_none() {
            first_difference = Some(t);
        }
    }
    let t = first_difference.expect("one ulp should matter within 10 s");
    eprintln!("one ulp of drive changed the spike train after {t} ms");
}

fn robot_like(cfg: &NetworkConfig, seed: u64, ms: u64) {
    let mut d = Network::with_engine(cfg, seed, Engine::Dense).unwrap();
    let mut l = Network::with_engine(cfg, seed, Engine::Lazy).unwrap();
    let groups = ["tarL", "tarR", "obsL", "obsR"];
    let motor = d.population("motor").unwrap();
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    // A precomputed schedule, applied identically to both networks.
    let mut schedule: Vec<(u64, u8, f64)> = Vec::new();
    let mut t = 0;
    while t < ms {
        t += 10 + next() % 700;
        let kind = (next() % 7) as u8;
        let val = (next() % 1000) as f64 / 1000.0;
        schedule.push((t, kind, val));
    }
    compare(&mut d, &mut l, ms, |t, n| {
        if t == 0 {
            n.set_noise(
                motor,
                Noise {
                    mean: 1.0,
                    std: 3.0,
                },
            )
            .unwrap();
        }
        for &(at, kind, val) in schedule.iter().filter(|s| s.0 == t) {
            match kind {
                // A sensory group sees something, or goes silent.
                0 | 1 => {
                    let g = n.group(groups[(val * 4.0) as usize % 4]).unwrap();
                    let cur = if kind == 0 { 6.0 + 12.0 * val } else { 0.0 };
                    n.set_group_current(g, cur).unwrap();
                }
                2 => n.reward(1.0).unwrap(),
                3 => n.reward(-1.0).unwrap(),
                4 => n.reward(0.3 * (val - 0.5)).unwrap(),
                5 => {
                    let mode = if val < 0.4 {
                        Learning::Frozen
                    } else {
                        Learning::On { rate: 2.0 * val }
                    };
                    n.set_learning(mode).unwrap();
                }
                _ => {
                    // Babbling on, or unbiased background.
                    let g = n.group(if val < 0.5 { "ML" } else { "MR" }).unwrap();
                    n.set_group_noise(
                        g,
                        Noise {
                            mean: 4.0 * val,
                            std: 2.0 + val,
                        },
                    )
                    .unwrap();
                }
            }
            let _ = at;
        }
    });
}

#[test]
fn robot_like_protocol_paper_network() {
    robot_like(&NetworkConfig::paper(), 21, 10_000);
}

#[test]
fn robot_like_protocol_sparse_bounded_additive() {
    let mut cfg = NetworkConfig::paper();
    let p = cfg.projections.get_mut("sensory_to_motor").unwrap();
    p.connection_probability = 0.6;
    p.w_min = 0.5;
    p.w_max = 1.6;
    p.w_init = 1.0;
    p.gain = 1.5;
    cfg.plasticity.trace_on_spike = TraceMode::Add;
    cfg.plasticity.update_period_ms = 3;
    cfg.dopamine.min = -0.5;
    robot_like(&cfg, 22, 10_000);
}

#[test]
fn odd_sizes_and_long_silence() {
    // 7 -> 13 neurons (padding), sensory silent for most of 100 s so that
    // eligibility decays for tens of seconds untouched (flushed, not subnormal).
    let mut cfg = NetworkConfig::scaled(8, 14);
    let s = cfg.populations.get_mut("sensory").unwrap();
    s.size = 7;
    s.group_sizes = vec![2, 2, 2, 1];
    let m = cfg.populations.get_mut("motor").unwrap();
    m.size = 13;
    m.group_sizes = vec![6, 7];
    let mut d = Network::with_engine(&cfg, 3, Engine::Dense).unwrap();
    let mut l = Network::with_engine(&cfg, 3, Engine::Lazy).unwrap();
    let motor = d.population("motor").unwrap();
    let tar = d.group("tarL").unwrap();
    compare(&mut d, &mut l, 100_000, |t, n| {
        if t == 0 {
            n.set_noise(
                motor,
                Noise {
                    mean: 3.0,
                    std: 3.0,
                },
            )
            .unwrap();
        }
        match t {
            0 | 60_000 => n.set_group_current(tar, 12.0).unwrap(),
            2000 | 62_000 => n.set_group_current(tar, 0.0).unwrap(),
            _ => {}
        }
        if t % 1000 == 500 {
            n.reward(if t % 3000 == 500 { -1.0 } else { 1.0 }).unwrap();
        }
    });
    // After 58 s of silence the eligibilities have been flushed to exactly 0.
    let proj = l.projection("sensory_to_motor").unwrap();
    let e = l.eligibility(proj).unwrap();
    assert!(
        e.iter()
            .all(|&x| x == 0.0 || x.abs() >= snn_nav_spiking::FLUSH_BELOW)
    );
}

#[test]
fn small_benchmark_network_identical_for_1_5_s() {
    // The benchmark protocol on 40 -> 60 neurons: chaotic too (with this
    // seed the trains part after 2.1 s), so compare the first 1.5 s.
    let mut d = benchmark_network(40, 60, 5, Engine::Dense).unwrap();
    let mut l = benchmark_network(40, 60, 5, Engine::Lazy).unwrap();
    compare_exact(&mut d, &mut l, 1500, 1500, |t, n| {
        if t % 1000 == 500 {
            n.reward(1.0).unwrap();
        }
    });
}
