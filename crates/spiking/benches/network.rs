//! The full network with learning on, in the benchmark protocol (see
//! `snn_nav_spiking::probe::benchmark_network`: dt 1 ms, sensory drive
//! U(6, 16) + N(0, 3²) noise per ms, motor 4 + the same noise, reward +1
//! once per simulated second), at 1×, 10× and 100× the paper's synapse
//! count, lazy and dense engines. Each iteration simulates one second (1000
//! steps); criterion reports wall time per simulated second.
//!
//! At 1000 → 2000 with gain 1 the motor neurons receive 10× the paper's
//! input and fire at ~175 Hz; the `_gain0.1` case scales the gain by
//! 100 / n_sensory so that they fire at the paper's ~10 Hz.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use snn_nav_spiking::probe::{benchmark_network_with_gain, run_benchmark_protocol};
use snn_nav_spiking::{Engine, Network, NetworkConfig, Noise};

fn network(c: &mut Criterion) {
    let cases = [
        ("1x_100to200", 100, 200, 1.0),
        ("10x_100to2000", 100, 2000, 1.0),
        ("100x_1000to2000", 1000, 2000, 1.0),
        ("100x_1000to2000_gain0.1", 1000, 2000, 0.1),
    ];
    for (name, ns, nm, gain) in cases {
        let big = ns * nm > 200_000;
        let mut g = c.benchmark_group(format!("network_{name}"));
        g.sample_size(if big { 10 } else { 30 });
        g.warm_up_time(Duration::from_secs(if big { 1 } else { 3 }));
        g.measurement_time(Duration::from_secs(if big { 15 } else { 8 }));
        for engine in [Engine::Lazy, Engine::Dense] {
            let mut net = benchmark_network_with_gain(ns, nm, gain, 1, engine).unwrap();
            // Past the first reward, so that dopamine is nonzero.
            run_benchmark_protocol(&mut net, if big { 1000 } else { 2000 });
            g.bench_function(format!("{engine:?}_1s"), |b| {
                b.iter(|| {
                    run_benchmark_protocol(&mut net, 1000);
                    black_box(net.dopamine())
                })
            });
        }
        g.finish();
    }
}

/// The 1× network's 300 neurons alone, in the same protocol but without
/// the projection: with their per-ms Gaussian noise, and without it (the
/// noise std 0, so no draws). Subtracted from the full network's time,
/// these split a simulated second into neuron update, noise and synapses.
fn parts(c: &mut Criterion) {
    let mut g = c.benchmark_group("network_1x_parts");
    g.sample_size(30);
    g.warm_up_time(Duration::from_secs(3));
    g.measurement_time(Duration::from_secs(8));
    for noisy in [true, false] {
        let mut net = neurons_only(noisy);
        run_benchmark_protocol(&mut net, 2000);
        let name = if noisy {
            "neurons_and_noise_1s"
        } else {
            "neurons_1s"
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                run_benchmark_protocol(&mut net, 1000);
                black_box(net.time_ms())
            })
        });
    }
    g.finish();
}

/// The benchmark network of `probe` with its projection removed, and with
/// or without the noise.
fn neurons_only(noisy: bool) -> Network {
    let mut cfg = NetworkConfig::scaled(100, 200);
    cfg.projections.clear();
    let mut net = Network::with_engine(&cfg, 1, Engine::Lazy).expect("valid config");
    let sensory = net.population("sensory").expect("scaled() has it");
    let motor = net.population("motor").expect("scaled() has it");
    let drive: Vec<f64> = (0..100).map(|k| 6.0 + 0.1 * k as f64).collect();
    net.set_neuron_currents(sensory, &drive).expect("finite");
    net.set_neuron_currents(motor, &[4.0; 200]).expect("finite");
    let std = if noisy { 3.0 } else { 0.0 };
    for p in [sensory, motor] {
        net.set_noise(p, Noise { mean: 0.0, std }).expect("finite");
    }
    net
}

criterion_group!(benches, network, parts);
criterion_main!(benches);
