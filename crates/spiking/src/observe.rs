//! Ids and observation types: spike raster, group spike counts, group mean
//! weights.

use std::collections::VecDeque;

/// A population of the network (index in name order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PopulationId(pub(crate) u16);

/// A named group of neurons (index in network order: populations by name,
/// then groups in their configured order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroupId(pub(crate) u16);

/// A projection (index in name order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ProjectionId(pub(crate) u16);

/// One neuron: its population and its index inside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NeuronId {
    /// The neuron's population.
    pub population: PopulationId,
    /// Index inside the population (0-based).
    pub index: u32,
}

impl PopulationId {
    /// The population's index (populations are numbered in name order).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}
impl GroupId {
    /// The group's index in network order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}
impl ProjectionId {
    /// The projection's index (projections are numbered in name order).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Where a group lives.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupInfo {
    /// The group's name.
    pub name: String,
    /// Its population.
    pub population: PopulationId,
    /// Index of its first neuron in the population.
    pub start: usize,
    /// Number of neurons.
    pub len: usize,
}

impl GroupInfo {
    /// The group's neurons as a range of population indices.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.start..self.start + self.len
    }
}

/// One recorded spike.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RasterSpike {
    /// Time stamp in ms: a spike of step k (covering [k, k+1] ms) is
    /// stamped k + 1, as in the Izhikevich reference.
    pub time_ms: u64,
    /// The neuron.
    pub neuron: NeuronId,
}

/// Spike raster with bounded memory: the newest `capacity` spikes are kept,
/// older ones are dropped and counted.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Raster {
    capacity: usize,
    spikes: VecDeque<RasterSpike>,
    dropped: u64,
}

impl Raster {
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        Raster {
            capacity,
            spikes: VecDeque::with_capacity(capacity.min(1 << 20)),
            dropped: 0,
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, s: RasterSpike) {
        if self.capacity == 0 {
            return;
        }
        if self.spikes.len() == self.capacity {
            self.spikes.pop_front();
            self.dropped += 1;
        }
        self.spikes.push_back(s);
    }

    /// Whether recording is on (capacity > 0).
    pub fn enabled(&self) -> bool {
        self.capacity > 0
    }

    /// Most spikes kept.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The kept spikes, oldest first (time, then neuron order).
    pub fn spikes(&self) -> impl ExactSizeIterator<Item = &RasterSpike> + '_ {
        self.spikes.iter()
    }

    /// Number of kept spikes.
    pub fn len(&self) -> usize {
        self.spikes.len()
    }

    /// Whether no spike is kept.
    pub fn is_empty(&self) -> bool {
        self.spikes.is_empty()
    }

    /// How many older spikes were dropped to stay within the capacity.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Whether any spike was dropped.
    pub fn truncated(&self) -> bool {
        self.dropped > 0
    }

    /// Empties the raster (capacity unchanged) and resets the drop count.
    pub fn clear(&mut self) {
        self.spikes.clear();
        self.dropped = 0;
    }
}

/// Spikes per group, accumulated since the previous take.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupCounts {
    /// Simulated ms covered (steps since the previous take).
    pub window_ms: u64,
    /// One entry per group, in network group order.
    pub groups: Vec<GroupCount>,
}

/// One group's spike count.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupCount {
    /// The group.
    pub group: GroupId,
    /// Its name.
    pub name: String,
    /// Spikes of all its neurons in the window.
    pub spikes: u64,
}

impl GroupCounts {
    /// The count of the named group.
    pub fn get(&self, name: &str) -> Option<u64> {
        self.groups
            .iter()
            .find(|g| g.name == name)
            .map(|g| g.spikes)
    }
    /// The count of a group.
    pub fn of(&self, g: GroupId) -> Option<u64> {
        self.groups.get(g.index()).map(|c| c.spikes)
    }
}

/// Mean weight of the synapses from one group onto another (one curve of
/// the paper's Figure 9).
#[derive(Debug, Clone, PartialEq)]
pub struct GroupWeight {
    /// The projection.
    pub projection: ProjectionId,
    /// Presynaptic group.
    pub pre: GroupId,
    /// Postsynaptic group.
    pub post: GroupId,
    /// `"tarL->MR"` style label.
    pub label: String,
    /// Mean weight (NaN when no synapse connects the two groups).
    pub mean: f64,
    /// Number of synapses averaged.
    pub synapses: usize,
}
