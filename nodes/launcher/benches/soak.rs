//! Soak: trains for an hour of simulated time over DDS (both nodes in one
//! process, lockstep, loopback) and samples the process's resident memory
//! and the real-time factor every 5 simulated minutes: memory must stay
//! flat and the real-time factor must not decay. Not part of the default
//! test run: `cargo bench -p snn-nav-launcher --bench soak` (about a
//! minute or two of wall time at ~50x).

use std::time::{Duration, Instant};

use snn_nav_brain::Phase;
use snn_nav_config::Configs;
use snn_nav_launcher::dds;
use snn_nav_session::ScenarioSource;

const HOUR_S: f64 = 3600.0;
const SAMPLE_S: u64 = 300;

fn rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

fn main() {
    let c = Configs::load(
        &[],
        &["launcher:protocol.record.raster_seconds:=0.0".to_owned()],
    )
    .expect("shipped configs");
    // As `snn-nav run` runs the nodes (see `dds::run_dds_blocking`).
    let _pinned = dds::pin_as_configured(&c).unwrap();
    let rt = dds::lockstep_runtime().unwrap();
    rt.block_on(async {
        let mut r = dds::start(&c, &dds::Placement::loopback(95)).await.unwrap();
        let sim = r.simulator().clone();
        let monitor = tokio::spawn(async move {
            let t0 = Instant::now();
            let start_ns = sim.status().time_ns;
            let mut next = SAMPLE_S;
            let mut last = (Instant::now(), 0u64);
            let mut rows = Vec::new();
            loop {
                tokio::time::sleep(Duration::from_millis(100)).await;
                let st = sim.status();
                let sim_s = (st.time_ns - start_ns) / 1_000_000_000;
                if sim_s >= next {
                    let now = Instant::now();
                    let rtf = (sim_s - last.1) as f64 / now.duration_since(last.0).as_secs_f64();
                    let rss = rss_kib().unwrap_or(0);
                    println!(
                        "sim {sim_s:>5} s  wall {:>6.1} s  real-time factor {rtf:>5.0}x  RSS {:>7} KiB",
                        t0.elapsed().as_secs_f64(),
                        rss
                    );
                    rows.push((rtf, rss));
                    last = (now, sim_s);
                    next += SAMPLE_S;
                }
                if !st.active && sim_s as f64 >= HOUR_S - 1.0 {
                    return rows;
                }
            }
        });
        r.phase(
            Phase::Train,
            ScenarioSource::Generated {
                seed: c.launcher.protocol.train.scenario_seed,
                episodes: None,
            },
            Some(HOUR_S),
            None,
            true,
        )
        .await
        .unwrap();
        let rows = monitor.await.unwrap();
        r.stop().await.unwrap();
        if let (Some(first), Some(last)) = (rows.first(), rows.last()) {
            println!(
                "first/last sample: real-time factor {:.0}x -> {:.0}x (ratio {:.2}), RSS {} -> {} KiB (ratio {:.2})",
                first.0,
                last.0,
                last.0 / first.0,
                first.1,
                last.1,
                last.1 as f64 / first.1.max(1) as f64
            );
        }
    });
}
