//! Tabular Q-learning on the same four sensors and the same reward signal
//! as the spiking brain: the paper's Q-learning counterparts, run on the
//! same scenarios with the same training budget.
//!
//! - **State**: where the target is seen (none, left, ahead, right: from the
//!   two target drives) × the proximity level of each ultrasonic reading
//!   (none, far, near: from the obstacle drive) = 4 × 3 × 3 = 36 states.
//! - **Actions**: `actions` evenly spaced turn rates in
//!   [−max_angular, max_angular], at the brain's governed forward speed.
//! - **Time**: one decision every `decision_periods` control periods, the
//!   rewards of those periods summed.
//! - **Learning**: one-step Q-learning, ε-greedy in training, greedy (and
//!   frozen) in testing.

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use snn_nav_brain::config::{DecodingConfig, EncodingConfig};
use snn_nav_brain::{Action, Phase, SensorInput, command, encode_obstacle, encode_target};

use crate::{Controller, ExperimentError};

/// Q-learning's parameters (`config/experiment.yaml`, `baselines.qlearning`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QLearningConfig {
    /// Control periods per decision.
    pub decision_periods: u32,
    /// Number of turn-rate actions (odd, so that "straight" is one).
    pub actions: u32,
    /// Learning rate α in (0, 1].
    pub alpha: f64,
    /// Discount γ per decision, in [0, 1).
    pub gamma: f64,
    /// Exploration ε in [0, 1] (training only).
    pub epsilon: f64,
    /// Target drives (normalised to [0, 1]) closer than this read as "ahead".
    pub ahead_margin: f64,
    /// Obstacle drive (normalised to [0, 1]) at or above which a side is "near".
    pub near_level: f64,
}

impl QLearningConfig {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), ExperimentError> {
        let bad = |field, message: String| ExperimentError::Protocol { field, message };
        if self.decision_periods == 0 {
            return Err(bad(
                "baselines.qlearning.decision_periods",
                "must be >= 1".into(),
            ));
        }
        if self.actions < 2 {
            return Err(bad("baselines.qlearning.actions", "must be >= 2".into()));
        }
        if !(self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(bad(
                "baselines.qlearning.alpha",
                format!("must be in (0, 1], got {}", self.alpha),
            ));
        }
        if !(self.gamma >= 0.0 && self.gamma < 1.0) {
            return Err(bad(
                "baselines.qlearning.gamma",
                format!("must be in [0, 1), got {}", self.gamma),
            ));
        }
        if !(0.0..=1.0).contains(&self.epsilon) {
            return Err(bad(
                "baselines.qlearning.epsilon",
                format!("must be in [0, 1], got {}", self.epsilon),
            ));
        }
        for (f, v) in [
            ("baselines.qlearning.ahead_margin", self.ahead_margin),
            ("baselines.qlearning.near_level", self.near_level),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(bad(f, format!("must be in [0, 1], got {v}")));
            }
        }
        Ok(())
    }
}

const STATES: usize = 36;

/// The tabular Q-learning agent.
#[derive(Debug, Clone)]
pub struct QLearning {
    cfg: QLearningConfig,
    encoding: EncodingConfig,
    decoding: DecodingConfig,
    q: Vec<f64>,
    rng: Xoshiro256PlusPlus,
    phase: Phase,
    periods_left: u32,
    acc_reward: f64,
    last: Option<(usize, usize)>,
    action: usize,
}

impl QLearning {
    /// A fresh agent (Q = 0) reading and driving like the brain.
    pub fn new(
        cfg: QLearningConfig,
        encoding: EncodingConfig,
        decoding: DecodingConfig,
        seed: u64,
    ) -> Result<Self, ExperimentError> {
        cfg.validate()?;
        let n = STATES * cfg.actions as usize;
        Ok(Self {
            action: cfg.actions as usize / 2,
            cfg,
            encoding,
            decoding,
            q: vec![0.0; n],
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            phase: Phase::Train,
            periods_left: 0,
            acc_reward: 0.0,
            last: None,
        })
    }

    /// The discrete state of a reading.
    pub fn state(&self, input: &SensorInput) -> usize {
        let e = &self.encoding;
        let tmax = e.target.current_seen + e.target.current_per_intensity;
        let t = [0, 1].map(|s| encode_target(&input.colour[s], e) / tmax);
        let target = if t[0] == 0.0 && t[1] == 0.0 {
            0
        } else if (t[0] - t[1]).abs() <= self.cfg.ahead_margin {
            2
        } else if t[0] > t[1] {
            1
        } else {
            3
        };
        let level = |s: usize| {
            let p = encode_obstacle(input.range[s], e) / e.obstacle.current_max;
            if p <= 0.0 {
                0
            } else if p < self.cfg.near_level {
                1
            } else {
                2
            }
        };
        target * 9 + level(0) * 3 + level(1)
    }

    fn row(&self, s: usize) -> &[f64] {
        let a = self.cfg.actions as usize;
        &self.q[s * a..(s + 1) * a]
    }

    fn greedy(&self, s: usize) -> usize {
        let row = self.row(s);
        // Ties go to the action nearest "straight", then the lowest index.
        let mid = row.len() / 2;
        (0..row.len())
            .max_by(|&i, &j| {
                row[i].total_cmp(&row[j]).then(
                    (j as i64 - mid as i64)
                        .abs()
                        .cmp(&(i as i64 - mid as i64).abs()),
                )
            })
            .unwrap_or(mid)
    }

    fn angular(&self, a: usize) -> f64 {
        let n = f64::from(self.cfg.actions - 1);
        let m = self.decoding.max_angular;
        -m + 2.0 * m * a as f64 / n
    }
}

impl Controller for QLearning {
    fn hold_periods(&self) -> u32 {
        self.encoding.hold_periods
    }

    fn name(&self) -> String {
        "q-learning".into()
    }

    fn set_phase(&mut self, phase: Phase) -> Result<(), ExperimentError> {
        self.phase = phase;
        self.periods_left = 0;
        self.acc_reward = 0.0;
        self.last = None;
        Ok(())
    }

    fn act(
        &mut self,
        input: &SensorInput,
        reward: f32,
        _target_reached: bool,
    ) -> Result<Action, ExperimentError> {
        self.acc_reward += f64::from(reward);
        if self.periods_left == 0 {
            let s = self.state(input);
            if self.phase == Phase::Train
                && let Some((ps, pa)) = self.last
            {
                let a = self.cfg.actions as usize;
                let best = self
                    .row(s)
                    .iter()
                    .copied()
                    .fold(f64::NEG_INFINITY, f64::max);
                let q = &mut self.q[ps * a + pa];
                *q += self.cfg.alpha * (self.acc_reward + self.cfg.gamma * best - *q);
            }
            self.acc_reward = 0.0;
            self.action =
                if self.phase == Phase::Train && self.rng.random::<f64>() < self.cfg.epsilon {
                    self.rng.random_range(0..self.cfg.actions as usize)
                } else {
                    self.greedy(s)
                };
            self.last = Some((s, self.action));
            self.periods_left = self.cfg.decision_periods;
        }
        self.periods_left -= 1;
        Ok(command(
            self.angular(self.action),
            input.range,
            &self.decoding,
        ))
    }
}
