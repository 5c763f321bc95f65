//! ns per normal of `NormalStream::fill` (320 per call, like one step).
use snn_nav_spiking::rng::NormalStream;
fn main() {
    let mut s = NormalStream::new(1, 0);
    let mut buf = vec![0.0; 320];
    let mut acc = 0.0;
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        let n = 200_000;
        for _ in 0..n {
            s.fill(&mut buf);
            acc += buf[7];
        }
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "{:.3} ns per normal, {:.3} us per 320",
            dt / (n as f64 * 320.0) * 1e9,
            dt / n as f64 * 1e6
        );
    }
    println!("{acc}");
}
