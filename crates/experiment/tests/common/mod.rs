//! The shipped configuration as the experiment tests use it: a short
//! protocol (300 s of training, 2 testing episodes) with sensor faults on.

use snn_nav_brain::BrainConfig;
use snn_nav_config::{ParamFile, shipped};
use snn_nav_experiment::{
    BrainController, Protocol, RecordProtocol, Setup, TestProtocol, TrainProtocol,
};
use snn_nav_session::{FaultConfig, SessionConfig};

/// The shipped world, reward and brain with the short protocol.
pub fn setup() -> (Setup, BrainConfig) {
    let sim = ParamFile::parse(shipped::SIMULATOR, "config/simulator.yaml")
        .unwrap()
        .node_params("/", "simulator")
        .unwrap();
    let brain: BrainConfig = ParamFile::parse(shipped::BRAIN, "config/brain.yaml")
        .unwrap()
        .node_params("/", "brain")
        .unwrap()
        .deserialize_keys(&BrainConfig::PARAMETER_KEYS)
        .unwrap();
    let setup = Setup {
        world: sim.deserialize_at(&["world"]).unwrap(),
        reward: sim.deserialize_at(&["reward"]).unwrap(),
        sensor_rule: None,
        session: SessionConfig {
            control_period: 0.01,
            noise_seed: 7,
            // Faults on, so that their generator and the latency queue
            // are part of what must be resumed.
            faults: FaultConfig {
                sensor_drop: 0.05,
                sensor_delay: 2,
                seed: 5,
            },
        },
        protocol: Protocol {
            train: TrainProtocol {
                sim_seconds: 300.0,
                scenario_seed: 1001,
                teacher: Default::default(),
            },
            test: TestProtocol {
                episodes: 2,
                scenario_seed: 2002,
                timeout: 0.0,
            },
            record: RecordProtocol {
                trajectory_every: 10,
                weights_every: 1.0,
                raster_seconds: 2.0,
            },
        },
    };
    (setup, brain)
}

/// A fresh brain controller (seed 1, 2 s rasters).
pub fn brain(cfg: &BrainConfig) -> BrainController {
    BrainController::new(cfg.clone(), 1, 2.0).unwrap()
}

/// The shipped reward node's rule (the sensors' teacher).
#[allow(dead_code)]
pub fn sensor_rule() -> snn_nav_reward::SensorRewardConfig {
    ParamFile::parse(shipped::REWARD, "config/reward.yaml")
        .unwrap()
        .node_params("/", "reward")
        .unwrap()
        .deserialize_at(&["rule"])
        .unwrap()
}
