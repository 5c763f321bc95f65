//! The network: populations, projections, dopamine, the per-step loop,
//! observation and state. See the crate documentation for the step order.
//!
//! This file holds the types and the construction; `input` the run-time
//! inputs and their checks, `step` the per-step loop, `observation` what
//! can be read back, and `codec` the encoding and decoding of the state.

mod codec;
mod input;
mod observation;
mod step;

use rand::{Rng, SeedableRng};

use crate::config::{IzhikevichParams, NetworkConfig, Normalization};
use crate::engine::{DenseEngine, Engine, Rule, SynapseEngine};
use crate::lazy::{LazyEngine, padded};
use crate::observe::{GroupId, GroupInfo, NeuronId, PopulationId, ProjectionId, Raster};
use crate::rng::{BLOCK, NormalStream, splitmix64};
use crate::simd::AVec;
use crate::{ConfigError, InputError};

/// Largest magnitude accepted for a drive current, a noise mean or a noise
/// standard deviation (model current units). Far beyond any useful input
/// (I = 10 makes a regular-spiking neuron fire at 20 Hz).
pub const MAX_CURRENT: f64 = 1.0e4;

/// Envelope kind of an encoded network state.
pub const STATE_KIND: &str = "snn-nav/network-state";
/// Version of the state payload format this build reads and writes.
pub const STATE_VERSION: u32 = 2;

/// Gaussian noise current: each step each neuron gets `mean + std × z`,
/// `z ~ N(0, 1)` drawn fresh every 1 ms step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Mean current (model units).
    pub mean: f64,
    /// Standard deviation (model units, ≥ 0).
    pub std: f64,
}

impl Noise {
    /// No noise.
    pub const OFF: Noise = Noise {
        mean: 0.0,
        std: 0.0,
    };
}

/// Whether weights learn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Learning {
    /// Training: `w ← clip(w + rate × DA × e)` at each weight update.
    On {
        /// Learning rate (≥ 0; 1 in the reference).
        rate: f64,
    },
    /// Testing: weights never change (bit-identical). Traces, eligibility
    /// and dopamine keep evolving exactly as when learning, so that turning
    /// learning back on resumes from a consistent state.
    Frozen,
}

#[derive(Debug, Clone)]
struct Pop {
    name: String,
    params: IzhikevichParams,
    n: usize,
    v: AVec,
    u: AVec,
    drive: AVec,
    noise_mean: AVec,
    noise_std: AVec,
    noisy: bool,
    rng: NormalStream,
    z: AVec,
    fired_mask: Vec<u8>,
    forced: Vec<u32>,
    forced_flag: Vec<bool>,
    group_of: Vec<u16>,
}

#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one per projection
enum EngineImpl {
    Dense(DenseEngine),
    Lazy(LazyEngine),
}

// `#[inline]`: called from the other files of this module, which may be
// compiled in other codegen units.
impl EngineImpl {
    #[inline]
    fn get(&self) -> &dyn SynapseEngine {
        match self {
            EngineImpl::Dense(e) => e,
            EngineImpl::Lazy(e) => e,
        }
    }
    #[inline]
    fn get_mut(&mut self) -> &mut dyn SynapseEngine {
        match self {
            EngineImpl::Dense(e) => e,
            EngineImpl::Lazy(e) => e,
        }
    }
}

#[derive(Debug, Clone)]
struct Proj {
    name: String,
    pre: usize,
    post: usize,
    exists: Option<Vec<bool>>,
    engine: EngineImpl,
}

/// A network of Izhikevich populations joined by DA-STDP projections.
/// Deterministic from its configuration and seed.
#[derive(Debug, Clone)]
pub struct Network {
    cfg: NetworkConfig,
    engine: Engine,
    seed: u64,
    pops: Vec<Pop>,
    traces: Vec<AVec>,
    syn: Vec<AVec>,
    fired: Vec<Vec<u32>>,
    groups: Vec<GroupInfo>,
    projs: Vec<Proj>,
    da: f64,
    learning: Learning,
    t: u64,
    spikes: Vec<NeuronId>,
    counts: Vec<u64>,
    counts_since: u64,
    raster: Raster,
}

/// Whether `cfg`'s rule needs the dense engine (a zero-sum normalisation,
/// which the lazy engine does not implement).
fn needs_dense(cfg: &NetworkConfig) -> bool {
    cfg.plasticity.normalization != Normalization::None
}

/// Whether `engine` implements `cfg`'s rule.
pub(crate) fn check_engine(cfg: &NetworkConfig, engine: Engine) -> Result<(), ConfigError> {
    if engine == Engine::Lazy && needs_dense(cfg) {
        return Err(ConfigError {
            field: "plasticity.normalization".into(),
            message: "zero_sum is implemented by the dense engine only (Network::new picks it)"
                .into(),
        });
    }
    Ok(())
}

impl Network {
    /// A network with the default engine ([`Engine::Lazy`]), or the dense
    /// one when the configuration needs it (a zero-sum
    /// `plasticity.normalization`, which only the dense engine implements).
    pub fn new(cfg: &NetworkConfig, seed: u64) -> Result<Network, ConfigError> {
        let engine = if needs_dense(cfg) {
            Engine::Dense
        } else {
            Engine::default()
        };
        Self::with_engine(cfg, seed, engine)
    }

    /// A network with the given synapse engine; an error if the engine
    /// does not implement the configuration (the lazy engine and a
    /// zero-sum normalisation).
    pub fn with_engine(
        cfg: &NetworkConfig,
        seed: u64,
        engine: Engine,
    ) -> Result<Network, ConfigError> {
        cfg.validate()?;
        check_engine(cfg, engine)?;
        Ok(Self::build(cfg, seed, engine, None))
    }

    /// Builds a validated configuration; `masks` (from a state file)
    /// replaces the seeded connection draw.
    fn build(
        cfg: &NetworkConfig,
        seed: u64,
        engine: Engine,
        masks: Option<Vec<Option<Vec<bool>>>>,
    ) -> Network {
        let names: Vec<&String> = cfg.populations.keys().collect();
        let mut pops = Vec::new();
        let mut groups = Vec::new();
        for (p, (name, pc)) in cfg.populations.iter().enumerate() {
            let n = pc.size as usize;
            let mut group_of = vec![0u16; n];
            let mut start = 0;
            for (gname, &gsize) in pc.group_names.iter().zip(&pc.group_sizes) {
                let len = gsize as usize;
                group_of[start..start + len].fill(groups.len() as u16);
                groups.push(GroupInfo {
                    name: gname.clone(),
                    population: PopulationId(p as u16),
                    start,
                    len,
                });
                start += len;
            }
            let iz = pc.izhikevich;
            pops.push(Pop {
                name: name.clone(),
                params: iz,
                n,
                v: AVec::filled(n, pc.v_init),
                u: AVec::filled(n, iz.b * pc.v_init),
                drive: AVec::zeros(n),
                noise_mean: AVec::zeros(n),
                noise_std: AVec::zeros(n),
                noisy: false,
                rng: NormalStream::new(seed, p as u64),
                z: AVec::zeros(n.div_ceil(BLOCK) * BLOCK),
                fired_mask: vec![0; n],
                forced: Vec::new(),
                forced_flag: vec![false; n],
                group_of,
            });
        }
        let mut masks = masks;
        let mut projs = Vec::new();
        for (q, (name, pc)) in cfg.projections.iter().enumerate() {
            let pre = names.iter().position(|n| **n == pc.pre).expect("validated");
            let post = names
                .iter()
                .position(|n| **n == pc.post)
                .expect("validated");
            let (n_pre, n_post) = (pops[pre].n, pops[post].n);
            let exists = match masks.as_mut() {
                Some(m) => m[q].take(),
                None if pc.connection_probability < 1.0 => {
                    let mut sm = seed ^ 0x5EED_C0AA_EC71_0000 ^ q as u64;
                    let mut rng =
                        rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(splitmix64(&mut sm));
                    Some(
                        (0..n_pre * n_post)
                            .map(|_| rng.random::<f64>() < pc.connection_probability)
                            .collect(),
                    )
                }
                None => None,
            };
            let rule = Rule::of(cfg, pc);
            // `+ 0.0` turns a configured -0.0 into +0.0.
            let w_init = pc.w_init + 0.0;
            let engine = match engine {
                Engine::Dense => EngineImpl::Dense(DenseEngine::new(
                    n_pre,
                    n_post,
                    rule,
                    w_init,
                    exists.clone(),
                )),
                Engine::Lazy => EngineImpl::Lazy(LazyEngine::new(
                    n_pre,
                    n_post,
                    rule,
                    w_init,
                    exists.as_deref(),
                )),
            };
            projs.push(Proj {
                name: name.clone(),
                pre,
                post,
                exists,
                engine,
            });
        }
        let n_groups = groups.len();
        Network {
            cfg: cfg.clone(),
            engine,
            seed,
            traces: pops.iter().map(|p| AVec::zeros(padded(p.n))).collect(),
            syn: pops.iter().map(|p| AVec::zeros(padded(p.n))).collect(),
            fired: pops.iter().map(|p| Vec::with_capacity(p.n)).collect(),
            pops,
            groups,
            projs,
            da: 0.0,
            learning: Learning::On {
                rate: cfg.learning_rate,
            },
            t: 0,
            spikes: Vec::new(),
            counts: vec![0; n_groups],
            counts_since: 0,
            raster: Raster::default(),
        }
    }

    /// The configuration the network was built from.
    pub fn config(&self) -> &NetworkConfig {
        &self.cfg
    }

    /// The synapse engine in use.
    pub fn engine(&self) -> Engine {
        self.engine
    }

    /// The seed the network was built with.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The population of that name.
    pub fn population(&self, name: &str) -> Option<PopulationId> {
        self.pops
            .iter()
            .position(|p| p.name == name)
            .map(|p| PopulationId(p as u16))
    }

    /// A population's name and size.
    pub fn population_info(&self, p: PopulationId) -> Option<(&str, usize)> {
        self.pops.get(p.index()).map(|p| (p.name.as_str(), p.n))
    }

    /// The group of that name.
    pub fn group(&self, name: &str) -> Option<GroupId> {
        self.groups
            .iter()
            .position(|g| g.name == name)
            .map(|g| GroupId(g as u16))
    }

    /// Where a group lives (population and index range).
    pub fn group_info(&self, g: GroupId) -> Option<&GroupInfo> {
        self.groups.get(g.index())
    }

    /// All groups, in network order.
    pub fn groups(&self) -> &[GroupInfo] {
        &self.groups
    }

    /// The projection of that name.
    pub fn projection(&self, name: &str) -> Option<ProjectionId> {
        self.projs
            .iter()
            .position(|p| p.name == name)
            .map(|p| ProjectionId(p as u16))
    }

    fn pop_index(&self, p: PopulationId) -> Result<usize, InputError> {
        if p.index() < self.pops.len() {
            Ok(p.index())
        } else {
            Err(InputError::UnknownId {
                kind: "population",
                id: p.index(),
            })
        }
    }

    fn group_ref(&self, g: GroupId) -> Result<&GroupInfo, InputError> {
        self.groups.get(g.index()).ok_or(InputError::UnknownId {
            kind: "group",
            id: g.index(),
        })
    }

    fn proj_ref(&self, p: ProjectionId) -> Result<&Proj, InputError> {
        self.projs.get(p.index()).ok_or(InputError::UnknownId {
            kind: "projection",
            id: p.index(),
        })
    }
}
