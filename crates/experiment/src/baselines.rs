//! Baselines on the same scenarios as the spiking brain:
//!
//! - [`Braitenberg`]: a hand-wired vehicle (Braitenberg's 2b/3a): the turn
//!   rate is the target intensity difference (turn toward it) plus the
//!   obstacle proximity difference (turn away), at the brain's forward
//!   speed, through the brain's own sensor encoding;
//! - [`QLearning`](crate::qlearning::QLearning): tabular Q-learning on the
//!   same four sensors and the same reward signal;
//! - the spiking network itself with no learning (its initial weights).
//!
//! [`run_baselines`] runs all three on the experiment's scenarios.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use snn_nav_brain::config::{DecodingConfig, EncodingConfig};
use snn_nav_brain::{Action, Phase, SensorInput, command, encode_obstacle, encode_target};

use crate::{Controller, ExperimentError};

/// The hand-wired vehicle's gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BraitenbergConfig {
    /// Turn rate (rad/s) per unit of target drive difference (left − right),
    /// the drive normalised to [0, 1].
    pub target_gain: f64,
    /// Turn rate (rad/s) per unit of obstacle drive difference (right − left).
    pub obstacle_gain: f64,
    /// Std (rad/s) of the Gaussian steps of a random turn-rate walk, the
    /// vehicle's exploration (the brain's counterpart is its background
    /// noise).
    pub noise_std: f64,
    /// Per-period decay of that walk, in [0, 1).
    pub noise_decay: f64,
}

/// A Braitenberg vehicle wired by hand.
#[derive(Debug, Clone)]
pub struct Braitenberg {
    cfg: BraitenbergConfig,
    encoding: EncodingConfig,
    decoding: DecodingConfig,
    rng: Xoshiro256PlusPlus,
    noise: f64,
}

impl Braitenberg {
    /// A vehicle reading its sensors through the brain's `encoding` and
    /// driving through its `decoding` (speed, governor, turn limit).
    pub fn new(
        cfg: BraitenbergConfig,
        encoding: EncodingConfig,
        decoding: DecodingConfig,
        seed: u64,
    ) -> Self {
        Self {
            cfg,
            encoding,
            decoding,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            noise: 0.0,
        }
    }
}

impl Controller for Braitenberg {
    fn hold_periods(&self) -> u32 {
        self.encoding.hold_periods
    }

    fn name(&self) -> String {
        "braitenberg".into()
    }

    fn set_phase(&mut self, _phase: Phase) -> Result<(), ExperimentError> {
        Ok(())
    }

    fn act(
        &mut self,
        input: &SensorInput,
        _reward: f32,
        _target_reached: bool,
    ) -> Result<Action, ExperimentError> {
        let e = &self.encoding;
        let tmax = e.target.current_seen + e.target.current_per_intensity;
        let omax = e.obstacle.current_max;
        let t = |s: usize| encode_target(&input.colour[s], e) / tmax;
        let o = |s: usize| encode_obstacle(input.range[s], e) / omax;
        let w = self.cfg.target_gain * (t(0) - t(1)) + self.cfg.obstacle_gain * (o(1) - o(0));
        self.noise = self.noise * self.cfg.noise_decay
            + self.cfg.noise_std
                * rand_distr::Distribution::<f64>::sample(
                    &rand_distr::StandardNormal,
                    &mut self.rng,
                );
        Ok(command(w + self.noise, input.range, &self.decoding))
    }
}

/// Every baseline's parameters (`config/experiment.yaml`, `baselines`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselinesConfig {
    /// The hand-wired vehicle.
    pub braitenberg: BraitenbergConfig,
    /// Tabular Q-learning.
    pub qlearning: crate::qlearning::QLearningConfig,
}

/// Runs the baselines on the same scenarios as the brain: the network
/// with no learning and the Braitenberg vehicle test only; Q-learning trains
/// with the brain's budget on the same training scenarios, then tests.
pub fn run_baselines(
    setup: &crate::Setup,
    brain: &snn_nav_brain::BrainConfig,
    cfg: &BaselinesConfig,
    seed: u64,
) -> Result<Vec<crate::ExperimentResult>, ExperimentError> {
    let mut out = Vec::new();
    let mut frozen = crate::BrainController::from_brain(
        snn_nav_brain::Brain::new(brain.clone(), seed)?,
        "snn-no-learning",
        0.0,
    );
    out.push(crate::run_experiment(setup, &mut frozen, false)?);
    let mut b = Braitenberg::new(
        cfg.braitenberg.clone(),
        brain.encoding.clone(),
        brain.decoding.clone(),
        seed,
    );
    out.push(crate::run_experiment(setup, &mut b, false)?);
    let mut q = crate::qlearning::QLearning::new(
        cfg.qlearning.clone(),
        brain.encoding.clone(),
        brain.decoding.clone(),
        seed,
    )?;
    out.push(crate::run_experiment(setup, &mut q, true)?);
    Ok(out)
}
