//! Scans the hand-wired vehicle's gains on the test scenarios (tuning aid):
//! `cargo run --release -p snn-nav-experiment --example braitenberg_scan`,
//! with TG, OG, NOISE as comma-separated lists and SEED the test scenarios'
//! seed (default 2002).
use snn_nav_brain::config::{DecodingConfig, EncodingConfig};
use snn_nav_config::{ParamFile, shipped};
use snn_nav_experiment::baselines::{Braitenberg, BraitenbergConfig};
use snn_nav_experiment::{
    Protocol, RecordProtocol, Setup, TestProtocol, TrainProtocol, run_experiment,
};

fn main() {
    let sim = ParamFile::parse(shipped::SIMULATOR, "sim")
        .unwrap()
        .node_params("/", "simulator")
        .unwrap();
    let brain = ParamFile::parse(shipped::BRAIN, "brain")
        .unwrap()
        .node_params("/", "brain")
        .unwrap();
    let enc: EncodingConfig = brain.deserialize_at(&["encoding"]).unwrap();
    let dec: DecodingConfig = brain.deserialize_at(&["decoding"]).unwrap();
    let setup = Setup {
        world: sim.deserialize_at(&["world"]).unwrap(),
        reward: sim.deserialize_at(&["reward"]).unwrap(),
        sensor_rule: None,
        session: snn_nav_session::SessionConfig {
            control_period: 0.01,
            noise_seed: 7,
            faults: Default::default(),
        },
        protocol: Protocol {
            train: TrainProtocol {
                sim_seconds: 0.0,
                scenario_seed: 1,
                teacher: Default::default(),
            },
            test: TestProtocol {
                episodes: 200,
                scenario_seed: std::env::var("SEED").map_or(2002, |s| s.parse().unwrap()),
                timeout: 0.0,
            },
            record: RecordProtocol {
                trajectory_every: 0,
                weights_every: 1.0,
                raster_seconds: 0.0,
            },
        },
    };
    let list = |k: &str, d: &str| {
        std::env::var(k)
            .unwrap_or(d.into())
            .split(',')
            .map(|x| x.parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    for tg in list("TG", "4") {
        for og in list("OG", "1") {
            for noise in list("NOISE", "0.012") {
                let cfg = BraitenbergConfig {
                    target_gain: tg,
                    obstacle_gain: og,
                    noise_std: noise,
                    noise_decay: 0.98,
                };
                let mut b = Braitenberg::new(cfg, enc.clone(), dec.clone(), 5);
                let r = run_experiment(&setup, &mut b, false).unwrap().test.rates();
                println!(
                    "tg={tg} og={og} noise={noise}: reached {:.1} collided {:.1} timeout {:.1} t {:.1}",
                    100.0 * r.reached,
                    100.0 * r.collided,
                    100.0 * r.timed_out,
                    r.mean_time_to_target
                );
            }
        }
    }
}
