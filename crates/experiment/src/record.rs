//! What the figures need beyond episodes and mean weights: spike rasters
//! and the weight change at the first reward (paper Figures 6C/7C, 8).

use serde::{Deserialize, Serialize};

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
