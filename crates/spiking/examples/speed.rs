//! Quick timing of the benchmark protocol (criterion's `cargo bench` is the
//! reference measurement):
//! `cargo run --release -p snn-nav-spiking --example speed -- [dense|lazy] [n_sensory n_motor] [seconds] [repeats]`.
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
    let secs: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(4);
    let reps: usize = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(7);
    let mut net = benchmark_network(ns, nm, 1, engine).unwrap();
    run_benchmark_protocol(&mut net, 2000);
    net.take_group_spike_counts();
    let mut speeds = Vec::new();
    for _ in 0..reps {
        let t0 = std::time::Instant::now();
        run_benchmark_protocol(&mut net, secs * 1000);
        speeds.push(secs as f64 / t0.elapsed().as_secs_f64());
    }
    let c = net.take_group_spike_counts();
    let total = (secs * reps as u64) as f64;
    let rate = |g: &str, n: f64| c.get(g).unwrap() as f64 / n / total;
    speeds.sort_by(f64::total_cmp);
    println!(
        "{engine:?} {ns}->{nm}: median {:.0}, best {:.0} simulated s per wall s; tarL {:.1} Hz, ML {:.1} Hz",
        speeds[speeds.len() / 2],
        speeds[speeds.len() - 1],
        rate("tarL", (ns / 4) as f64),
        rate("ML", (nm / 2) as f64)
    );
}
