//! Simulation speed: 1 ms physics steps with a sensor update (and a wheel
//! command) every 10 ms, 3 obstacles, shipped config. One iteration is one
//! simulated second; criterion's throughput line (`elem/s`) is therefore
//! simulated seconds per wall second. Target: >= 20 000.
//!
//! `cargo bench -p snn-nav-world`; the median is in
//! `target/criterion/world/<name>/new/estimates.json`. Without criterion:
//! `cargo test -p snn-nav-world --release --test speed -- --ignored --nocapture`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use snn_nav_world::{Scenario, WheelSpeeds, World, WorldConfig};

fn shipped_config() -> WorldConfig {
    let text = include_str!("../../../config/simulator.yaml");
    let doc: serde_yaml_ng::Value = serde_yaml_ng::from_str(text).expect("yaml");
    let world = doc["simulator"]["ros__parameters"]["world"].clone();
    serde_yaml_ng::from_value(world).expect("world config")
}

/// A robot circling left (radius 0.4 m) through scenario 7, where that
/// circle touches nothing and the colour sensors see the target or an
/// obstacle about 60 % of the time; episodes end by timeout (60 s) and
/// restart from the same scenario (the reset is part of the measured cost).
struct Driver {
    world: World,
    scenario: Scenario,
    wheels: WheelSpeeds,
    vary: bool,
    tick: u32,
    episodes: u64,
}

impl Driver {
    fn new(vary: bool) -> Self {
        let cfg = shipped_config();
        let scenario = Scenario::generate(&cfg, 7).expect("scenario");
        assert_eq!(scenario.obstacles.len(), 3);
        let world = World::new(&cfg, scenario.clone(), 1).expect("world");
        Driver {
            world,
            scenario,
            wheels: WheelSpeeds::new(4.0, 6.0),
            vary,
            tick: 0,
            episodes: 0,
        }
    }

    /// One simulated second: 100 x (command, 10 physics steps, sense).
    fn simulated_second(&mut self) -> f32 {
        let mut acc = 0.0f32;
        for _ in 0..100 {
            self.tick = self.tick.wrapping_add(1);
            let w = if self.vary {
                // A brain's output changes every update.
                let d = 0.01 * (self.tick % 64) as f64;
                WheelSpeeds::new(self.wheels.left + d, self.wheels.right - d)
            } else {
                self.wheels
            };
            let _ = self.world.set_wheel_speeds(w);
            if self.world.advance(10).is_some() {
                self.episodes += 1;
                let s = self.scenario.clone();
                let _ = self.world.reset(s, self.episodes);
            }
            let r = self.world.sense();
            acc += r.colour[0].intensity + r.ultrasonic[1].range.min(10.0);
        }
        acc
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("world");
    g.throughput(Throughput::Elements(1));
    let mut d = Driver::new(false);
    g.bench_function("sim_second_constant_arc", |b| {
        b.iter(|| black_box(d.simulated_second()))
    });
    let mut d = Driver::new(true);
    g.bench_function("sim_second_changing_command", |b| {
        b.iter(|| black_box(d.simulated_second()))
    });

    // Components.
    let mut d = Driver::new(false);
    g.throughput(Throughput::Elements(10));
    g.bench_function("physics_10_steps", |b| {
        b.iter(|| {
            if d.world.advance(10).is_some() {
                let s = d.scenario.clone();
                let _ = d.world.reset(s, 0);
                let _ = d.world.set_wheel_speeds(d.wheels);
            }
        })
    });
    let mut d = Driver::new(false);
    d.world.set_wheel_speeds(d.wheels).expect("command");
    d.world.advance(500);
    g.throughput(Throughput::Elements(1));
    g.bench_function("sense", |b| b.iter(|| black_box(d.world.sense())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
