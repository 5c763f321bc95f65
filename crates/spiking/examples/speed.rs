//! Quick timing of the benchmark protocol: `cargo run --release -p snn-nav-spiking --example speed -- [dense|lazy] [n_sensory n_motor] [seconds]`.
use snn_nav_spiking::Engine;
use snn_nav_spiking::probe::{benchmark_network, run_benchmark_protocol};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let engine = match args.get(1).map(String::as_str) {
        Some("dense") => Engine::Dense,
        _ => Engine::Lazy,
    };
    let ns: i64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let nm: i64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(200);
    let secs: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(20);
    let mut net = benchmark_network(ns, nm, 1, engine).unwrap();
    run_benchmark_protocol(&mut net, 2000);
    net.take_group_spike_counts();
    let t0 = std::time::Instant::now();
    run_benchmark_protocol(&mut net, secs * 1000);
    let dt = t0.elapsed().as_secs_f64();
    let c = net.take_group_spike_counts();
    let rate = |g: &str, n: f64| c.get(g).unwrap() as f64 / n / secs as f64;
    println!(
        "{engine:?} {ns}->{nm}: {:.0} simulated s per wall s ({:.3} us/ms); tarL {:.1} Hz, ML {:.1} Hz",
        secs as f64 / dt,
        dt * 1e6 / (secs as f64 * 1000.0),
        rate("tarL", (ns / 4) as f64),
        rate("ML", (nm / 2) as f64)
    );
}
