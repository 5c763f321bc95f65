//! The full network with learning on, in the benchmark protocol (see
//! `snn_nav_spiking::probe::benchmark_network`), at 1×, 10× and 100× the
//! paper's synapse count, dense and lazy engines. Each iteration simulates
//! one second (1000 steps); criterion reports the time per simulated second.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use snn_nav_spiking::Engine;
use snn_nav_spiking::probe::{benchmark_network, run_benchmark_protocol};

fn network(c: &mut Criterion) {
    let sizes = [
        ("1x_100to200", 100, 200),
        ("10x_100to2000", 100, 2000),
        ("100x_1000to2000", 1000, 2000),
    ];
    for (name, ns, nm) in sizes {
        let mut g = c.benchmark_group(format!("network_{name}"));
        g.sample_size(if ns * nm > 200_000 { 10 } else { 30 });
        g.measurement_time(Duration::from_secs(if ns * nm > 200_000 { 20 } else { 8 }));
        for engine in [Engine::Lazy, Engine::Dense] {
            let mut net = benchmark_network(ns, nm, 1, engine).unwrap();
            // Warm up past the first reward so dopamine is nonzero.
            run_benchmark_protocol(&mut net, 2000);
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

criterion_group!(benches, network);
criterion_main!(benches);
