//! Cost of the observation calls on the paper's network.
use snn_nav_spiking::Engine;
use snn_nav_spiking::probe::{benchmark_network, run_benchmark_protocol};
fn main() {
    for engine in [Engine::Lazy, Engine::Dense] {
        let mut net = benchmark_network(100, 200, 1, engine).unwrap();
        run_benchmark_protocol(&mut net, 1500);
        let t0 = std::time::Instant::now();
        let mut acc = 0.0;
        for _ in 0..200 {
            acc += net.group_mean_weights()[0].mean;
        }
        let gw = t0.elapsed().as_secs_f64() / 200.0;
        let t0 = std::time::Instant::now();
        for _ in 0..200 {
            acc += net.encode().len() as f64;
        }
        let enc = t0.elapsed().as_secs_f64() / 200.0;
        println!(
            "{engine:?}: group_mean_weights {:.1} us, encode {:.1} us ({acc})",
            gw * 1e6,
            enc * 1e6
        );
    }
}
