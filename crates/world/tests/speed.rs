//! A quick speed figure without criterion:
//!
//! `cargo test -p snn-nav-world --release --test speed -- --ignored --nocapture`
//!
//! Same workload as `benches/world.rs` (1 ms steps, sense and command every
//! 10 ms, 3 obstacles, scenario 7, robot circling). Prints the median of 7
//! runs of 20 simulated seconds, as simulated seconds per wall second.

mod common;

use std::time::Instant;

use common::*;
use snn_nav_world::{Scenario, WheelSpeeds, World};

#[test]
#[ignore = "timing; run on demand"]
fn simulated_seconds_per_wall_second() {
    let cfg = shipped_config();
    let scenario = Scenario::generate(&cfg, 7).unwrap();
    let mut world = World::new(&cfg, scenario.clone(), 1).unwrap();
    let wheels = WheelSpeeds::new(4.0, 6.0);
    let mut acc = 0.0f32;
    let mut ratios = Vec::new();
    for _ in 0..7 {
        let t0 = Instant::now();
        for _ in 0..2000 {
            world.set_wheel_speeds(wheels).unwrap();
            if world.advance(10).is_some() {
                world.reset(scenario.clone(), 1).unwrap();
            }
            let r = world.sense();
            acc += r.colour[0].intensity;
        }
        ratios.push(20.0 / t0.elapsed().as_secs_f64());
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    println!("simulated s per wall s: median {median:.0} (runs: {ratios:.0?}; checksum {acc})");
    assert!(median > 1000.0, "{median}");
}
