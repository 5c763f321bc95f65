//! What the figures need from inside the brain: spike rasters at the
//! start of each phase (paper Figures 6C, 7C) and the weight change at the
//! first target reward (Figure 8). The [`Recorder`] is driven by whoever
//! runs the brain (the in-process experiment, the brain node), so both
//! record the same thing at the same periods.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};
use snn_nav_spiking::Network;

use crate::{Brain, Phase};

/// A named block of neurons in a raster or a weight matrix.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Block {
    /// Group name (`tarL`, `ML`, ...).
    pub name: String,
    /// First row (raster: overall neuron index; matrix: row or column).
    pub start: u32,
    /// Number of neurons.
    pub len: u32,
}

/// Spikes of every neuron over a window at the start of a phase.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RasterRecord {
    /// Simulated time of the window's start since the phase began (s).
    pub t0: f64,
    /// Window length (s).
    pub duration: f64,
    /// `(time since t0 in ms, neuron row)`; rows number the neurons of every
    /// group in order (sensory groups first, then motor).
    pub spikes: Vec<(f32, u32)>,
    /// The groups, by row.
    pub groups: Vec<Block>,
    /// Spikes dropped because the recorder's capacity was reached.
    pub dropped: u64,
}

/// A plastic projection's full weight matrix (row-major pre × post).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WeightMatrix {
    /// Presynaptic neurons (rows).
    pub pre: u32,
    /// Postsynaptic neurons (columns).
    pub post: u32,
    /// Weights, row-major.
    pub w: Vec<f64>,
    /// Presynaptic groups (row blocks).
    pub pre_groups: Vec<Block>,
    /// Postsynaptic groups (column blocks).
    pub post_groups: Vec<Block>,
}

/// The weights just before the first target reward of training and a
/// second later (paper Figure 8).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WeightChange {
    /// Simulated time of the reward since training began (s).
    pub t: f64,
    /// How long after the reward `after` was taken (s).
    pub window: f64,
    /// Before the reward.
    pub before: WeightMatrix,
    /// After the window.
    pub after: WeightMatrix,
}

/// Most spikes a raster keeps (about 10 s of the paper's network).
pub const RASTER_CAPACITY: usize = 100_000;

/// Periods after the first target reward at which the "after" weights are
/// taken (1 s at the paper's 10 ms).
pub const FIRST_REWARD_PERIODS: u32 = 100;

/// The raster recorded so far in `net` (every group's neurons as rows, in
/// network group order), times relative to the first spike kept.
pub fn raster_record(net: &Network, t0_ms: u64) -> RasterRecord {
    let mut groups = Vec::new();
    let mut row_of = HashMap::new();
    let mut row = 0u32;
    for g in net.groups() {
        groups.push(Block {
            name: g.name.clone(),
            start: row,
            len: g.len as u32,
        });
        for (k, i) in g.range().enumerate() {
            row_of.insert((g.population.index(), i as u32), row + k as u32);
        }
        row += g.len as u32;
    }
    let r = net.raster();
    let spikes = r
        .spikes()
        .filter_map(|s| {
            let row = row_of.get(&(s.neuron.population.index(), s.neuron.index))?;
            Some((s.time_ms.saturating_sub(t0_ms) as f32, *row))
        })
        .collect();
    RasterRecord {
        t0: 0.0,
        duration: 0.0,
        spikes,
        groups,
        dropped: r.dropped(),
    }
}

/// The weight matrix of the network's first plastic projection.
pub fn weight_matrix(net: &Network) -> Option<WeightMatrix> {
    let (name, p) = net.config().projections.iter().find(|(_, p)| p.plastic)?;
    let w = net.weights(net.projection(name)?).ok()?;
    let blocks = |pop: &str| -> Vec<Block> {
        net.groups()
            .iter()
            .filter(|g| {
                net.population_info(g.population)
                    .is_some_and(|(n, _)| n == pop)
            })
            .map(|g| Block {
                name: g.name.clone(),
                start: g.start as u32,
                len: g.len as u32,
            })
            .collect()
    };
    let size = |pop: &str| {
        net.population(pop)
            .and_then(|p| net.population_info(p))
            .map_or(0, |(_, n)| n as u32)
    };
    Some(WeightMatrix {
        pre: size(&p.pre),
        post: size(&p.post),
        w,
        pre_groups: blocks(&p.pre),
        post_groups: blocks(&p.post),
    })
}

/// What a [`Recorder`] collected.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Records {
    /// One raster per phase started, in order.
    pub rasters: Vec<(Phase, RasterRecord)>,
    /// The weight change at the first target reward in training.
    pub first_reward: Option<WeightChange>,
}

/// Records rasters and the first-reward weight change while a brain runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorder {
    raster_periods: u32,
    period_s: f64,
    raster: Option<(Phase, u64, u32)>,
    first: Option<(WeightMatrix, f64, u32)>,
    phase_start_s: f64,
    records: Records,
}

impl Recorder {
    /// Rasters of `raster_seconds` at the start of each phase (0: none);
    /// `period_s` is the brain's control period.
    pub fn new(raster_seconds: f64, period_s: f64) -> Self {
        Self {
            raster_periods: (raster_seconds / period_s).round().max(0.0) as u32,
            period_s,
            raster: None,
            first: None,
            phase_start_s: 0.0,
            records: Records::default(),
        }
    }

    /// A phase starts now (`t_s`: simulated time of its first period).
    pub fn phase_started(&mut self, brain: &mut Brain, t_s: f64) {
        self.close_raster(brain);
        self.phase_start_s = t_s;
        if self.raster_periods > 0 {
            let net = brain.network_mut();
            net.enable_raster(RASTER_CAPACITY);
            net.raster_mut().clear();
            self.raster = Some((
                brain.phase(),
                brain.network().time_ms(),
                self.raster_periods,
            ));
        }
    }

    /// Before a period: `target_reward` when its reward is for reaching
    /// the target (opens the first-reward window once, in training).
    pub fn before_tick(&mut self, brain: &Brain, target_reward: bool, t_s: f64) {
        if target_reward
            && brain.phase() == Phase::Train
            && self.first.is_none()
            && self.records.first_reward.is_none()
            && let Some(before) = weight_matrix(brain.network())
        {
            self.first = Some((before, t_s - self.phase_start_s, FIRST_REWARD_PERIODS));
        }
    }

    /// After a period.
    pub fn after_tick(&mut self, brain: &mut Brain) {
        if let Some((_, _, left)) = self.raster.as_mut() {
            *left = left.saturating_sub(1);
            if *left == 0 {
                self.close_raster(brain);
            }
        }
        if let Some((_, _, left)) = self.first.as_mut() {
            *left = left.saturating_sub(1);
            if *left == 0
                && let Some((before, t, _)) = self.first.take()
                && let Some(after) = weight_matrix(brain.network())
            {
                self.records.first_reward = Some(WeightChange {
                    t,
                    window: f64::from(FIRST_REWARD_PERIODS) * self.period_s,
                    before,
                    after,
                });
            }
        }
    }

    fn close_raster(&mut self, brain: &mut Brain) {
        if let Some((phase, t0, left)) = self.raster.take() {
            let mut r = raster_record(brain.network(), t0);
            r.duration = f64::from(self.raster_periods - left) * self.period_s;
            brain.network_mut().enable_raster(0);
            self.records.rasters.push((phase, r));
        }
    }

    /// Its state, to go on later with [`Recorder::restore`]; `None` while a
    /// raster window is open, since the spikes of that window are kept in
    /// the network's raster, which the network state does not carry.
    pub fn save(&self) -> Option<RecorderState> {
        if self.raster.is_some() {
            return None;
        }
        Some(RecorderState {
            raster_periods: self.raster_periods,
            period_s: self.period_s,
            first: self.first.clone(),
            phase_start_s: self.phase_start_s,
            records: self.records.clone(),
        })
    }

    /// A recorder that goes on from a [`Recorder::save`]d state.
    pub fn restore(state: RecorderState) -> Self {
        Self {
            raster_periods: state.raster_periods,
            period_s: state.period_s,
            raster: None,
            first: state.first,
            phase_start_s: state.phase_start_s,
            records: state.records,
        }
    }

    /// Everything recorded so far (an open raster is closed first).
    pub fn take(&mut self, brain: &mut Brain) -> Records {
        self.close_raster(brain);
        std::mem::take(&mut self.records)
    }
}

/// A [`Recorder`]'s state outside raster windows ([`Recorder::save`]),
/// serde-serialisable (floats round-trip exactly through JSON with
/// `serde_json`'s `float_roundtrip`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecorderState {
    raster_periods: u32,
    period_s: f64,
    first: Option<(WeightMatrix, f64, u32)>,
    phase_start_s: f64,
    records: Records,
}
