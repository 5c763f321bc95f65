//! The network's configuration: populations, groups, projections, plasticity
//! and dopamine constants. Values come from `config/brain.yaml`
//! (`brain.ros__parameters.network`), never from constants in code.
//!
//! The layout is valid as a ROS 2 parameter file: nested maps and arrays of
//! scalars only (a ROS 2 parameter cannot be a list of maps), so populations
//! and projections are maps keyed by name and groups are two parallel
//! arrays. Maps are ordered by name ([`BTreeMap`]), so neuron numbering and
//! random streams do not depend on the order of keys in the file.

use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Largest population accepted (neurons).
pub const MAX_POPULATION_SIZE: i64 = 1 << 20;
/// Largest current one spike may inject (`|gain × w_max|`), far beyond any
/// useful value; keeps the summed input finite.
pub const MAX_SPIKE_CURRENT: f64 = 1e6;
/// Largest projection accepted (pre × post synapse slots).
pub const MAX_PROJECTION_SYNAPSES: u64 = 1 << 27;

/// Everything that defines a network's shape and constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkConfig {
    /// Populations of Izhikevich neurons, by name.
    pub populations: BTreeMap<String, PopulationConfig>,
    /// Synaptic projections between populations, by name.
    pub projections: BTreeMap<String, ProjectionConfig>,
    /// DA-STDP constants (paper Table 2).
    pub plasticity: PlasticityConfig,
    /// Dopamine decay and bounds.
    pub dopamine: DopamineConfig,
    /// Learning rate at start-up: `w += learning_rate × DA × eligibility`
    /// (1 in the reference). Changed at run time with
    /// [`crate::Network::set_learning`].
    pub learning_rate: f64,
}

/// One population of Izhikevich neurons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PopulationConfig {
    /// Number of neurons (> 0).
    pub size: i64,
    /// Izhikevich parameters shared by the population.
    pub izhikevich: IzhikevichParams,
    /// Initial membrane potential v (mV); the recovery variable starts at
    /// `u = b × v_init`.
    pub v_init: f64,
    /// Names of the population's groups, in neuron order (unique across the
    /// whole network).
    pub group_names: Vec<String>,
    /// Size of each group (> 0), parallel to `group_names`; they must sum to
    /// `size`. Group k holds the neurons after those of groups 0..k.
    pub group_sizes: Vec<i64>,
}

/// Izhikevich (2003) parameters: `v' = 0.04v² + 5v + 140 − u + I`,
/// `u' = a(bv − u)`; on `v ≥ 30`: `v ← c`, `u ← u + d`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IzhikevichParams {
    /// Time scale of the recovery variable (1/ms).
    pub a: f64,
    /// Sensitivity of the recovery variable to v (dimensionless).
    pub b: f64,
    /// After-spike reset of v (mV).
    pub c: f64,
    /// After-spike increment of u (mV/ms).
    pub d: f64,
}

impl IzhikevichParams {
    /// Regular spiking, the paper's Table 1: a = 0.02, b = 0.2, c = −65, d = 8.
    pub const REGULAR_SPIKING: IzhikevichParams = IzhikevichParams {
        a: 0.02,
        b: 0.2,
        c: -65.0,
        d: 8.0,
    };
}

/// A projection: synapses from every (or a random subset of) neuron of
/// `pre` to every neuron of `post`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProjectionConfig {
    /// Presynaptic population name.
    pub pre: String,
    /// Postsynaptic population name.
    pub post: String,
    /// Probability that a pre/post pair is connected, in (0, 1]; exactly 1
    /// means all-to-all. Below 1 the pairs are drawn once from the network
    /// seed.
    pub connection_probability: f64,
    /// Initial weight of every synapse (dimensionless), in `[w_min, w_max]`.
    pub w_init: f64,
    /// Lower weight bound (≥ 0).
    pub w_min: f64,
    /// Upper weight bound (≥ `w_min`).
    pub w_max: f64,
    /// Whether DA-STDP changes these weights.
    pub plastic: bool,
    /// Synaptic gain: a presynaptic spike injects `gain × w` into the
    /// postsynaptic neuron's current one step later (model current units
    /// per unit weight).
    pub gain: f64,
}

/// What a spike does to its neuron's STDP trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TraceMode {
    /// `x ← 1` (nearest-spike, as in Izhikevich's code; the reference).
    Set,
    /// `x ← x + 1` (all-to-all).
    Add,
}

/// How a weight update shares dopamine's change among the synapses of one
/// presynaptic neuron.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalization {
    /// Every synapse on its own: `w ← clip(w + rate × DA × e)` (the paper's
    /// rule, the reference).
    #[default]
    None,
    /// Zero-sum (subtractive heterosynaptic normalisation): each update
    /// uses `e − ē_i`, where `ē_i` is the mean eligibility of the synapses
    /// of the same presynaptic neuron in the projection, so that before
    /// clipping the update leaves each neuron's summed outgoing weight
    /// unchanged. Dopamine then moves a sensory neuron's weight from one
    /// motor neuron to another, never all of them up or down together: the
    /// common part of the eligibility (which a stimulus that comes and goes
    /// with the reward gives every synapse of its neurons) no longer drives
    /// them to a bound. Implemented by [`Engine::Dense`](crate::Engine) only.
    ZeroSum,
}

impl Normalization {
    /// The name a configuration file gives it.
    pub fn name(self) -> &'static str {
        match self {
            Normalization::None => "none",
            Normalization::ZeroSum => "zero_sum",
        }
    }
}

/// The canonical DA-STDP constants (paper Table 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlasticityConfig {
    /// Factor applied to every STDP trace each 1 ms step, in (0, 1].
    pub trace_decay_per_ms: f64,
    /// What a spike does to its neuron's trace.
    pub trace_on_spike: TraceMode,
    /// LTP factor: a post spike adds `a_plus × x_pre` to eligibility.
    pub a_plus: f64,
    /// LTD factor: a pre spike adds `a_minus × x_post` to eligibility.
    pub a_minus: f64,
    /// Factor applied to every eligibility after each weight update, in
    /// [1e-6, 1].
    pub eligibility_decay: f64,
    /// Weights are updated every this many ms (at steps t with t % period == 0).
    pub update_period_ms: i64,
    /// How an update shares the change among a presynaptic neuron's
    /// synapses. Optional (default [`Normalization::None`]) so that the
    /// configurations inside state files written before it still load.
    #[serde(default)]
    pub normalization: Normalization,
}

/// Dopamine: `reward(r)` adds r, then the level is clamped to `[min, max]`;
/// it decays by `decay_per_ms` each step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DopamineConfig {
    /// Factor applied to dopamine each 1 ms step, in (0, 1].
    pub decay_per_ms: f64,
    /// Lower bound (≤ 0).
    pub min: f64,
    /// Upper bound (≥ 0).
    pub max: f64,
}

fn err(field: impl Into<String>, message: impl Into<String>) -> ConfigError {
    ConfigError {
        field: field.into(),
        message: message.into(),
    }
}

fn finite(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(err(field, format!("must be finite, got {v}")))
    }
}

fn factor(field: &str, v: f64) -> Result<(), ConfigError> {
    if v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(err(field, format!("must be in (0, 1], got {v}")))
    }
}

impl NetworkConfig {
    /// Checks every value; the error names the offending field
    /// (`network.populations.sensory.group_sizes[2]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.populations.is_empty() {
            return Err(err(
                "network.populations",
                "at least one population is required",
            ));
        }
        if self.populations.len() > u16::MAX as usize {
            return Err(err("network.populations", "too many populations"));
        }
        let mut group_names = BTreeSet::new();
        for (name, p) in &self.populations {
            let f = format!("network.populations.{name}");
            if name.is_empty() {
                return Err(err("network.populations", "a population name is empty"));
            }
            if p.size <= 0 {
                return Err(err(
                    format!("{f}.size"),
                    format!("must be > 0, got {}", p.size),
                ));
            }
            if p.size > MAX_POPULATION_SIZE {
                return Err(err(
                    format!("{f}.size"),
                    format!("must be <= {MAX_POPULATION_SIZE}, got {}", p.size),
                ));
            }
            let iz = &p.izhikevich;
            for (k, v) in [("a", iz.a), ("b", iz.b), ("c", iz.c), ("d", iz.d)] {
                finite(&format!("{f}.izhikevich.{k}"), v)?;
            }
            finite(&format!("{f}.v_init"), p.v_init)?;
            if p.v_init >= 30.0 {
                return Err(err(
                    format!("{f}.v_init"),
                    format!("must be below the 30 mV spike threshold, got {}", p.v_init),
                ));
            }
            if p.group_names.is_empty() {
                return Err(err(
                    format!("{f}.group_names"),
                    "at least one group is required",
                ));
            }
            if p.group_names.len() != p.group_sizes.len() {
                return Err(err(
                    format!("{f}.group_sizes"),
                    format!(
                        "has {} entries but group_names has {}",
                        p.group_sizes.len(),
                        p.group_names.len()
                    ),
                ));
            }
            let mut sum: i64 = 0;
            for (k, (g, &s)) in p.group_names.iter().zip(&p.group_sizes).enumerate() {
                if g.is_empty() {
                    return Err(err(format!("{f}.group_names[{k}]"), "is empty"));
                }
                if !group_names.insert(g.clone()) {
                    return Err(err(
                        format!("{f}.group_names[{k}]"),
                        format!("group name {g:?} is used twice in the network"),
                    ));
                }
                if s <= 0 {
                    return Err(err(
                        format!("{f}.group_sizes[{k}]"),
                        format!("size of group {g:?} must be > 0, got {s}"),
                    ));
                }
                sum = sum.saturating_add(s);
            }
            if sum != p.size {
                return Err(err(
                    format!("{f}.group_sizes"),
                    format!("sum to {sum} but the population has size {}", p.size),
                ));
            }
        }
        if self.projections.len() > u16::MAX as usize {
            return Err(err("network.projections", "too many projections"));
        }
        for (name, pr) in &self.projections {
            let f = format!("network.projections.{name}");
            let pre = self.populations.get(&pr.pre).ok_or_else(|| {
                err(
                    format!("{f}.pre"),
                    format!("no population named {:?}", pr.pre),
                )
            })?;
            let post = self.populations.get(&pr.post).ok_or_else(|| {
                err(
                    format!("{f}.post"),
                    format!("no population named {:?}", pr.post),
                )
            })?;
            let slots = pre.size as u64 * post.size as u64;
            if slots > MAX_PROJECTION_SYNAPSES {
                return Err(err(
                    f.clone(),
                    format!("{slots} synapse slots exceed the limit of {MAX_PROJECTION_SYNAPSES}"),
                ));
            }
            let p = pr.connection_probability;
            if !(p > 0.0 && p <= 1.0) {
                return Err(err(
                    format!("{f}.connection_probability"),
                    format!("must be in (0, 1], got {p}"),
                ));
            }
            finite(&format!("{f}.w_min"), pr.w_min)?;
            finite(&format!("{f}.w_max"), pr.w_max)?;
            finite(&format!("{f}.w_init"), pr.w_init)?;
            finite(&format!("{f}.gain"), pr.gain)?;
            if pr.w_min < 0.0 {
                return Err(err(
                    format!("{f}.w_min"),
                    format!("must be >= 0, got {}", pr.w_min),
                ));
            }
            if pr.w_min > pr.w_max {
                return Err(err(
                    format!("{f}.w_max"),
                    format!("must be >= w_min ({}), got {}", pr.w_min, pr.w_max),
                ));
            }
            if (pr.gain * pr.w_max).abs() > MAX_SPIKE_CURRENT {
                return Err(err(
                    format!("{f}.gain"),
                    format!(
                        "gain × w_max must be within ±{MAX_SPIKE_CURRENT} (one spike's current), got {}",
                        pr.gain * pr.w_max
                    ),
                ));
            }
            if pr.w_init < pr.w_min || pr.w_init > pr.w_max {
                return Err(err(
                    format!("{f}.w_init"),
                    format!("must be in [{}, {}], got {}", pr.w_min, pr.w_max, pr.w_init),
                ));
            }
        }
        let s = &self.plasticity;
        factor(
            "network.plasticity.trace_decay_per_ms",
            s.trace_decay_per_ms,
        )?;
        factor("network.plasticity.eligibility_decay", s.eligibility_decay)?;
        if s.eligibility_decay < 1e-6 {
            return Err(err(
                "network.plasticity.eligibility_decay",
                format!("must be >= 1e-6, got {}", s.eligibility_decay),
            ));
        }
        finite("network.plasticity.a_plus", s.a_plus)?;
        finite("network.plasticity.a_minus", s.a_minus)?;
        if s.update_period_ms < 1 || s.update_period_ms > 1_000_000 {
            return Err(err(
                "network.plasticity.update_period_ms",
                format!("must be in [1, 1000000], got {}", s.update_period_ms),
            ));
        }
        let d = &self.dopamine;
        factor("network.dopamine.decay_per_ms", d.decay_per_ms)?;
        finite("network.dopamine.min", d.min)?;
        finite("network.dopamine.max", d.max)?;
        if d.min > 0.0 {
            return Err(err(
                "network.dopamine.min",
                format!("must be <= 0, got {}", d.min),
            ));
        }
        if d.max < 0.0 {
            return Err(err(
                "network.dopamine.max",
                format!("must be >= 0, got {}", d.max),
            ));
        }
        finite("network.learning_rate", self.learning_rate)?;
        if self.learning_rate < 0.0 {
            return Err(err(
                "network.learning_rate",
                format!("must be >= 0, got {}", self.learning_rate),
            ));
        }
        Ok(())
    }

    /// The paper's network (Tables 1-3): sensory (100: tarL, tarR, obsL,
    /// obsR of 25) all-to-all onto motor (200: ML, MR of 100), w 1 in
    /// [0, 4], Table 2 plasticity. The same values as `config/brain.yaml`;
    /// for tests and benchmarks (the brain reads the file).
    pub fn paper() -> NetworkConfig {
        Self::scaled(100, 200)
    }

    /// The paper's network shape with `n_sensory` sensory neurons (4 equal
    /// groups; a multiple of 4) and `n_motor` motor neurons (2 equal groups;
    /// even). Used by the scaling benchmarks.
    pub fn scaled(n_sensory: i64, n_motor: i64) -> NetworkConfig {
        let q = n_sensory / 4;
        let h = n_motor / 2;
        let mut populations = BTreeMap::new();
        populations.insert(
            "sensory".to_owned(),
            PopulationConfig {
                size: n_sensory,
                izhikevich: IzhikevichParams::REGULAR_SPIKING,
                v_init: -65.0,
                group_names: ["tarL", "tarR", "obsL", "obsR"].map(String::from).to_vec(),
                group_sizes: vec![q, q, q, n_sensory - 3 * q],
            },
        );
        populations.insert(
            "motor".to_owned(),
            PopulationConfig {
                size: n_motor,
                izhikevich: IzhikevichParams::REGULAR_SPIKING,
                v_init: -65.0,
                group_names: ["ML", "MR"].map(String::from).to_vec(),
                group_sizes: vec![h, n_motor - h],
            },
        );
        let mut projections = BTreeMap::new();
        projections.insert(
            "sensory_to_motor".to_owned(),
            ProjectionConfig {
                pre: "sensory".to_owned(),
                post: "motor".to_owned(),
                connection_probability: 1.0,
                w_init: 1.0,
                w_min: 0.0,
                w_max: 4.0,
                plastic: true,
                gain: 1.0,
            },
        );
        NetworkConfig {
            populations,
            projections,
            plasticity: PlasticityConfig::TABLE_2,
            dopamine: DopamineConfig::TABLE_2,
            learning_rate: 1.0,
        }
    }
}

impl PlasticityConfig {
    /// The paper's Table 2 values (trace 0.99/ms, set on spike, A+ 1,
    /// A− −1.1, eligibility 0.95 every 5 ms).
    pub const TABLE_2: PlasticityConfig = PlasticityConfig {
        trace_decay_per_ms: 0.99,
        trace_on_spike: TraceMode::Set,
        normalization: Normalization::None,
        a_plus: 1.0,
        a_minus: -1.1,
        eligibility_decay: 0.95,
        update_period_ms: 5,
    };
}

impl DopamineConfig {
    /// The paper's Table 2 values: × 0.995 per ms, bounds [−1, 1].
    pub const TABLE_2: DopamineConfig = DopamineConfig {
        decay_per_ms: 0.995,
        min: -1.0,
        max: 1.0,
    };
}
