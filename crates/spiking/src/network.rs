//! The network: populations, projections, dopamine, the per-step loop,
//! observation and state. See the crate documentation for the step order.

use rand::{Rng, SeedableRng};

use crate::config::{IzhikevichParams, NetworkConfig, TraceMode};
use crate::engine::{DenseEngine, Engine, Rule, Side, SynapseEngine, flush};
use crate::lazy::{LazyEngine, padded};
use crate::neuron::{Cells, Input, population_step};
use crate::observe::{
    GroupCount, GroupCounts, GroupId, GroupInfo, GroupWeight, NeuronId, PopulationId, ProjectionId,
    Raster, RasterSpike,
};
use crate::rng::{BLOCK, LANES, NormalStream, splitmix64};
use crate::simd::{AVec, per_isa};
use crate::state::{Reader, Writer};
use crate::{ConfigError, InputError, StateError};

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

impl EngineImpl {
    fn get(&self) -> &dyn SynapseEngine {
        match self {
            EngineImpl::Dense(e) => e,
            EngineImpl::Lazy(e) => e,
        }
    }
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

fn check_current(what: impl FnOnce() -> String, x: f64) -> Result<(), InputError> {
    if !x.is_finite() {
        return Err(InputError::NotFinite {
            what: what(),
            value: x,
        });
    }
    if x.abs() > MAX_CURRENT {
        return Err(InputError::OutOfRange {
            what: what(),
            value: x,
            min: -MAX_CURRENT,
            max: MAX_CURRENT,
        });
    }
    Ok(())
}

fn check_noise(what: &str, noise: Noise) -> Result<(), InputError> {
    check_current(|| format!("{what} noise mean"), noise.mean)?;
    if !noise.std.is_finite() {
        return Err(InputError::NotFinite {
            what: format!("{what} noise std"),
            value: noise.std,
        });
    }
    if !(0.0..=MAX_CURRENT).contains(&noise.std) {
        return Err(InputError::OutOfRange {
            what: format!("{what} noise std"),
            value: noise.std,
            min: 0.0,
            max: MAX_CURRENT,
        });
    }
    Ok(())
}

fn check_rate(mode: Learning) -> Result<(), InputError> {
    if let Learning::On { rate } = mode {
        if !rate.is_finite() {
            return Err(InputError::NotFinite {
                what: "learning rate".into(),
                value: rate,
            });
        }
        if !(0.0..=1e6).contains(&rate) {
            return Err(InputError::OutOfRange {
                what: "learning rate".into(),
                value: rate,
                min: 0.0,
                max: 1e6,
            });
        }
    }
    Ok(())
}

impl Network {
    /// A network with the default engine ([`Engine::Lazy`]).
    pub fn new(cfg: &NetworkConfig, seed: u64) -> Result<Network, ConfigError> {
        Self::with_engine(cfg, seed, Engine::default())
    }

    /// A network with the given synapse engine.
    pub fn with_engine(
        cfg: &NetworkConfig,
        seed: u64,
        engine: Engine,
    ) -> Result<Network, ConfigError> {
        cfg.validate()?;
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

    // ----- names and ids -------------------------------------------------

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

    // ----- inputs --------------------------------------------------------

    /// Sets the constant drive of every neuron of group `g`, held until
    /// changed.
    pub fn set_group_current(&mut self, g: GroupId, current: f64) -> Result<(), InputError> {
        let info = self.group_ref(g)?;
        let (p, range) = (info.population.index(), info.range());
        check_current(|| format!("current of group {}", info.name), current)?;
        self.pops[p].drive[range].fill(current);
        Ok(())
    }

    /// Sets the constant drive of each neuron of population `p`
    /// (`currents.len()` = population size), held until changed.
    pub fn set_neuron_currents(
        &mut self,
        p: PopulationId,
        currents: &[f64],
    ) -> Result<(), InputError> {
        let pi = self.pop_index(p)?;
        let pop = &self.pops[pi];
        if currents.len() != pop.n {
            return Err(InputError::Length {
                what: format!("currents of population {}", pop.name),
                expected: pop.n,
                got: currents.len(),
            });
        }
        for (k, &c) in currents.iter().enumerate() {
            check_current(
                || format!("current of neuron {k} of population {}", pop.name),
                c,
            )?;
        }
        self.pops[pi].drive.copy_from_slice(currents);
        Ok(())
    }

    /// Sets the Gaussian noise of every neuron of population `p`.
    pub fn set_noise(&mut self, p: PopulationId, noise: Noise) -> Result<(), InputError> {
        let pi = self.pop_index(p)?;
        check_noise(&format!("population {}", self.pops[pi].name), noise)?;
        let n = self.pops[pi].n;
        self.set_noise_range(pi, 0..n, noise);
        Ok(())
    }

    /// Sets the Gaussian noise of every neuron of group `g`.
    pub fn set_group_noise(&mut self, g: GroupId, noise: Noise) -> Result<(), InputError> {
        let info = self.group_ref(g)?.clone();
        check_noise(&format!("group {}", info.name), noise)?;
        self.set_noise_range(info.population.index(), info.range(), noise);
        Ok(())
    }

    fn set_noise_range(&mut self, pi: usize, r: std::ops::Range<usize>, noise: Noise) {
        let pop = &mut self.pops[pi];
        pop.noise_mean[r.clone()].fill(noise.mean);
        pop.noise_std[r].fill(noise.std);
        pop.noisy = pop.noise_std.iter().any(|&s| s != 0.0);
    }

    /// Makes a neuron spike in the next step whatever its potential (its
    /// state is integrated as usual, then reset as after a spike).
    pub fn force_spike(&mut self, n: NeuronId) -> Result<(), InputError> {
        let pi = self.pop_index(n.population)?;
        let pop = &mut self.pops[pi];
        let k = n.index as usize;
        if k >= pop.n {
            return Err(InputError::UnknownId {
                kind: "neuron",
                id: k,
            });
        }
        if !pop.forced_flag[k] {
            pop.forced_flag[k] = true;
            pop.forced.push(n.index);
        }
        Ok(())
    }

    /// Makes every neuron of group `g` spike in the next step.
    pub fn force_group_spike(&mut self, g: GroupId) -> Result<(), InputError> {
        let info = self.group_ref(g)?.clone();
        for k in info.range() {
            self.force_spike(NeuronId {
                population: info.population,
                index: k as u32,
            })?;
        }
        Ok(())
    }

    /// Reward (r > 0) or punishment (r < 0): `DA ← clamp(DA + r, min, max)`
    /// at once (it counts for the next step's weight update).
    pub fn reward(&mut self, r: f64) -> Result<(), InputError> {
        if !r.is_finite() {
            return Err(InputError::NotFinite {
                what: "reward".into(),
                value: r,
            });
        }
        let d = &self.cfg.dopamine;
        self.da = (self.da + r).max(d.min).min(d.max);
        Ok(())
    }

    /// Switches between learning and frozen weights.
    pub fn set_learning(&mut self, mode: Learning) -> Result<(), InputError> {
        check_rate(mode)?;
        if mode == Learning::Frozen && self.learning != Learning::Frozen {
            for pr in &mut self.projs {
                pr.engine.get_mut().freeze(self.t);
            }
        }
        self.learning = mode;
        Ok(())
    }

    /// The current learning mode.
    pub fn learning(&self) -> Learning {
        self.learning
    }

    // ----- the step ----------------------------------------------------------

    /// Advances the network by one 1 ms step (see the crate documentation
    /// for the order) and returns the neurons that fired in it, population
    /// by population, ascending.
    pub fn step(&mut self) -> &[NeuronId] {
        step(self);
        &self.spikes
    }

    /// The step itself; compiled once per instruction set (the same IEEE
    /// operations on every path, so the same bits).
    #[inline(always)]
    fn step_inner(&mut self) {
        let t = self.t;
        let Network {
            cfg,
            pops,
            traces,
            syn,
            fired,
            projs,
            spikes,
            counts,
            raster,
            ..
        } = self;
        spikes.clear();
        // (8 of the previous step: trace decay) and 1-3: input currents,
        // neuron update, spikes, in one pass per population.
        let td = cfg.plasticity.trace_decay_per_ms;
        for (p, pop) in pops.iter_mut().enumerate() {
            let n = pop.n;
            if pop.noisy {
                pop.rng.fill(&mut pop.z);
            }
            let f = &mut fired[p];
            f.clear();
            population_step(
                Cells {
                    v: &mut pop.v,
                    u: &mut pop.u,
                    syn: &mut syn[p][..n],
                    trace: &mut traces[p][..n],
                },
                Input {
                    drive: &pop.drive,
                    mean: &pop.noise_mean,
                    std: &pop.noise_std,
                    z: if pop.noisy { Some(&pop.z[..n]) } else { None },
                },
                td,
                &pop.params,
                &mut pop.fired_mask,
                f,
            );
            for &k in &pop.forced {
                let ku = k as usize;
                if let Err(pos) = f.binary_search(&k) {
                    f.insert(pos, k);
                    pop.v[ku] = pop.params.c;
                    pop.u[ku] += pop.params.d;
                }
                pop.forced_flag[ku] = false;
            }
            pop.forced.clear();
        }
        // 4-5. pairing (traces before this step's spikes), transmission.
        for pr in projs.iter_mut() {
            pr.engine.get_mut().pair_and_transmit(
                t,
                Side {
                    fired: &fired[pr.pre],
                    trace: &traces[pr.pre],
                },
                Side {
                    fired: &fired[pr.post],
                    trace: &traces[pr.post],
                },
                &mut syn[pr.post],
            );
        }
        // 6. traces of the neurons that fired.
        let set = cfg.plasticity.trace_on_spike == TraceMode::Set;
        for (p, f) in fired.iter().enumerate() {
            let tr = &mut traces[p];
            for &k in f {
                let x = &mut tr[k as usize];
                *x = if set { 1.0 } else { *x + 1.0 };
            }
        }
        // 7. weight update.
        if t.is_multiple_of(cfg.plasticity.update_period_ms as u64) {
            let inc = match self.learning {
                Learning::On { rate } => Some(rate * self.da),
                Learning::Frozen => None,
            };
            for pr in projs.iter_mut() {
                pr.engine.get_mut().update(t, inc);
            }
        }
        // 8. decays (the traces' decay is done at the start of the next
        // step, fused with the neuron update: equivalent, nothing reads them
        // in between; `traces()` applies it).
        self.da = flush(self.da * cfg.dopamine.decay_per_ms);
        // 9. observation.
        for (p, f) in fired.iter().enumerate() {
            let pop = &pops[p];
            for &k in f {
                let id = NeuronId {
                    population: PopulationId(p as u16),
                    index: k,
                };
                spikes.push(id);
                counts[pop.group_of[k as usize] as usize] += 1;
                raster.push(RasterSpike {
                    time_ms: t + 1,
                    neuron: id,
                });
            }
        }
        self.t = t + 1;
    }

    /// Runs `ms` steps (spikes are counted per group and recorded in the
    /// raster as usual).
    pub fn run(&mut self, ms: u32) {
        for _ in 0..ms {
            self.step();
        }
    }

    // ----- observation -------------------------------------------------------

    /// Simulated time: the number of steps done (ms).
    pub fn time_ms(&self) -> u64 {
        self.t
    }

    /// Dopamine level now.
    pub fn dopamine(&self) -> f64 {
        self.da
    }

    /// [`Network::take_group_spike_counts`] without the names: each
    /// group's count, in network group order, into `out` (its old content
    /// replaced, its storage reused); returns the simulated ms covered.
    pub fn take_group_spike_counts_into(&mut self, out: &mut Vec<u64>) -> u64 {
        out.clear();
        out.extend_from_slice(&self.counts);
        let window = self.t - self.counts_since;
        self.counts.fill(0);
        self.counts_since = self.t;
        window
    }

    /// Spikes per group since the previous take (or since start-up).
    pub fn take_group_spike_counts(&mut self) -> GroupCounts {
        let mut counts = Vec::with_capacity(self.groups.len());
        let window_ms = self.take_group_spike_counts_into(&mut counts);
        let groups = self
            .groups
            .iter()
            .zip(counts)
            .enumerate()
            .map(|(g, (info, spikes))| GroupCount {
                group: GroupId(g as u16),
                name: info.name.clone(),
                spikes,
            })
            .collect();
        GroupCounts { window_ms, groups }
    }

    /// Current weights of a projection, row-major pre × post (0 where no
    /// synapse exists).
    pub fn weights(&self, p: ProjectionId) -> Result<Vec<f64>, InputError> {
        Ok(self.proj_ref(p)?.engine.get().weights())
    }

    /// Current eligibilities of a projection, row-major pre × post.
    pub fn eligibility(&self, p: ProjectionId) -> Result<Vec<f64>, InputError> {
        Ok(self.proj_ref(p)?.engine.get().eligibility())
    }

    /// Which synapses exist, row-major pre × post; `None` when all-to-all.
    pub fn connections(&self, p: ProjectionId) -> Result<Option<&[bool]>, InputError> {
        Ok(self.proj_ref(p)?.exists.as_deref())
    }

    /// STDP traces of a population's neurons (after the last step's decay).
    pub fn traces(&self, p: PopulationId) -> Result<Vec<f64>, InputError> {
        let pi = self.pop_index(p)?;
        let td = self.cfg.plasticity.trace_decay_per_ms;
        Ok(self.traces[pi][..self.pops[pi].n]
            .iter()
            .map(|&x| flush(x * td))
            .collect())
    }

    /// Membrane potentials v and recovery variables u of a population.
    pub fn membrane(&self, p: PopulationId) -> Result<(&[f64], &[f64]), InputError> {
        let pi = self.pop_index(p)?;
        Ok((&self.pops[pi].v, &self.pops[pi].u))
    }

    /// Mean weight for every (pre group, post group) pair of every
    /// projection, projections in name order, then pre groups, then post
    /// groups: with the paper's network, the 8 curves of Figure 9 / Table 3.
    /// Does not change the network.
    pub fn group_mean_weights(&self) -> Vec<GroupWeight> {
        let mut out = Vec::new();
        for (q, pr) in self.projs.iter().enumerate() {
            let w = pr.engine.get().weights();
            let n_post = self.pops[pr.post].n;
            for (gi, pre_g) in self.groups.iter().enumerate() {
                if pre_g.population.index() != pr.pre {
                    continue;
                }
                for (gj, post_g) in self.groups.iter().enumerate() {
                    if post_g.population.index() != pr.post {
                        continue;
                    }
                    let (sum, count) = match &pr.exists {
                        // Eight partial sums, so that the adds do not wait
                        // on each other (and vectorise).
                        None => {
                            let mut acc = [0.0f64; 8];
                            for i in pre_g.range() {
                                let row = &w[i * n_post..][post_g.range()];
                                let (lines, rest) = row.as_chunks::<8>();
                                for line in lines {
                                    for (a, &x) in acc.iter_mut().zip(line) {
                                        *a += x;
                                    }
                                }
                                for (a, &x) in acc.iter_mut().zip(rest) {
                                    *a += x;
                                }
                            }
                            (acc.iter().sum::<f64>(), pre_g.len * post_g.len)
                        }
                        Some(m) => {
                            let (mut sum, mut count) = (0.0, 0usize);
                            for i in pre_g.range() {
                                for j in post_g.range() {
                                    let k = i * n_post + j;
                                    if m[k] {
                                        sum += w[k];
                                        count += 1;
                                    }
                                }
                            }
                            (sum, count)
                        }
                    };
                    out.push(GroupWeight {
                        projection: ProjectionId(q as u16),
                        pre: GroupId(gi as u16),
                        post: GroupId(gj as u16),
                        label: format!("{}->{}", pre_g.name, post_g.name),
                        mean: if count == 0 {
                            f64::NAN
                        } else {
                            sum / count as f64
                        },
                        synapses: count,
                    });
                }
            }
        }
        out
    }

    /// Starts recording spikes into a raster that keeps the newest `cap`
    /// spikes (0 turns recording off). Clears any previous raster.
    pub fn enable_raster(&mut self, cap: usize) {
        self.raster = Raster::with_capacity(cap);
    }

    /// The spike raster.
    pub fn raster(&self) -> &Raster {
        &self.raster
    }

    /// The spike raster, to clear it after reading.
    pub fn raster_mut(&mut self) -> &mut Raster {
        &mut self.raster
    }

    // ----- state -----------------------------------------------------------

    /// The complete state (everything needed to continue bit-exactly,
    /// except the raster), sealed in a [`snn_nav_persist::seal`] envelope of
    /// kind [`STATE_KIND`], version [`STATE_VERSION`]. See the crate
    /// documentation for the layout.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::default();
        let json = serde_json::to_vec(&self.cfg).expect("a config always serialises");
        w.bytes(&json);
        w.u64(self.seed);
        w.u8(match self.engine {
            Engine::Dense => 0,
            Engine::Lazy => 1,
        });
        w.u64(self.t);
        w.f64(self.da);
        match self.learning {
            Learning::Frozen => {
                w.u8(0);
                w.f64(0.0);
            }
            Learning::On { rate } => {
                w.u8(1);
                w.f64(rate);
            }
        }
        w.u64(self.counts_since);
        for &c in &self.counts {
            w.u64(c);
        }
        for (p, pop) in self.pops.iter().enumerate() {
            w.f64s(&pop.v);
            w.f64s(&pop.u);
            w.f64s(&pop.drive);
            w.f64s(&self.syn[p][..pop.n]);
            w.f64s(&pop.noise_mean);
            w.f64s(&pop.noise_std);
            w.f64s(&self.traces[p][..pop.n]);
            for &f in &pop.forced_flag {
                w.u8(f as u8);
            }
            let (lanes, fix) = pop.rng.state();
            for word in lanes {
                for x in word {
                    w.u64(x);
                }
            }
            for x in fix {
                w.u64(x);
            }
        }
        for pr in &self.projs {
            match &pr.exists {
                None => w.u8(0),
                Some(m) => {
                    w.u8(1);
                    for &x in m {
                        w.u8(x as u8);
                    }
                }
            }
            pr.engine.get().encode(&mut w);
        }
        snn_nav_persist::seal(STATE_KIND, STATE_VERSION, &w.buf)
    }

    /// Rebuilds a network from [`Network::encode`]'s bytes. Another kind or
    /// version, a truncated, corrupt or inconsistent state is an error,
    /// never a panic.
    pub fn decode(bytes: &[u8]) -> Result<Network, StateError> {
        let payload = snn_nav_persist::open(bytes, STATE_KIND, STATE_VERSION)?;
        let mut r = Reader::new(payload);
        let json = r.bytes("configuration")?;
        let cfg: NetworkConfig = serde_json::from_slice(json)
            .map_err(|e| StateError::Malformed(format!("configuration: {e}")))?;
        cfg.validate().map_err(StateError::Config)?;
        // Refuse before allocating when the payload cannot hold the arrays.
        let neurons: u64 = cfg.populations.values().map(|p| p.size as u64).sum();
        let slots: u64 = cfg
            .projections
            .values()
            .map(|p| cfg.populations[&p.pre].size as u64 * cfg.populations[&p.post].size as u64)
            .sum();
        let min_bytes = neurons * 57 + slots * 16;
        let left = (payload.len() - json.len()) as u64;
        if min_bytes > left {
            return Err(StateError::Truncated {
                what: "network arrays".into(),
                at: json.len() + 8,
                needed: usize::try_from(min_bytes).unwrap_or(usize::MAX),
                left: left as usize,
            });
        }
        let seed = r.u64("seed")?;
        let engine = match r.u8("engine")? {
            0 => Engine::Dense,
            1 => Engine::Lazy,
            x => return Err(StateError::Malformed(format!("unknown engine tag {x}"))),
        };
        let t = r.u64("time")?;
        let da = r.f64("dopamine")?;
        let d = &cfg.dopamine;
        if !(da >= d.min && da <= d.max) {
            return Err(StateError::Malformed(format!(
                "dopamine {da} outside [{}, {}]",
                d.min, d.max
            )));
        }
        let tag = r.u8("learning mode")?;
        let rate = r.f64("learning rate")?;
        let learning = match tag {
            0 => Learning::Frozen,
            1 => Learning::On { rate },
            x => return Err(StateError::Malformed(format!("unknown learning mode {x}"))),
        };
        check_rate(learning).map_err(|e| StateError::Malformed(e.to_string()))?;
        let counts_since = r.u64("count window start")?;
        if counts_since > t {
            return Err(StateError::Malformed(
                "count window starts in the future".into(),
            ));
        }
        let mut net = Network::build(&cfg, seed, engine, Some(vec![None; cfg.projections.len()]));
        net.t = t;
        net.da = da;
        net.learning = learning;
        net.counts_since = counts_since;
        for c in net.counts.iter_mut() {
            *c = r.u64("group counts")?;
        }
        for p in 0..net.pops.len() {
            let n = net.pops[p].n;
            let name = net.pops[p].name.clone();
            let v = r.f64s("v", n)?;
            let u = r.f64s("u", n)?;
            let drive = r.f64s("drive", n)?;
            let syn = r.f64s("pending synaptic input", n)?;
            let mean = r.f64s("noise mean", n)?;
            let std = r.f64s("noise std", n)?;
            let tr = r.f64s("traces", n)?;
            let forced = r.raw("forced spikes", n)?;
            let bad = |what: &str| StateError::Malformed(format!("population {name}: {what}"));
            if v.iter()
                .chain(&u)
                .chain(&syn)
                .chain(&tr)
                .any(|x| !x.is_finite())
            {
                return Err(bad("non-finite v, u, synaptic input or trace"));
            }
            if tr.iter().any(|&x| x < 0.0) {
                return Err(bad("negative trace"));
            }
            for k in 0..n {
                check_current(|| "drive".into(), drive[k]).map_err(|e| bad(&e.to_string()))?;
                check_noise(
                    "neuron",
                    Noise {
                        mean: mean[k],
                        std: std[k],
                    },
                )
                .map_err(|e| bad(&e.to_string()))?;
            }
            if forced.iter().any(|&f| f > 1) {
                return Err(bad("forced-spike flag not 0/1"));
            }
            let mut s = [[0u64; LANES]; 4];
            for word in s.iter_mut() {
                for x in word.iter_mut() {
                    *x = r.u64("noise generator")?;
                }
            }
            let mut fix = [0u64; 4];
            for x in fix.iter_mut() {
                *x = r.u64("noise generator")?;
            }
            let rng =
                NormalStream::from_state(s, fix).ok_or_else(|| bad("all-zero generator state"))?;
            let pop = &mut net.pops[p];
            pop.v = AVec::from(&v[..]);
            pop.u = AVec::from(&u[..]);
            pop.drive = AVec::from(&drive[..]);
            pop.noise_mean = AVec::from(&mean[..]);
            pop.noise_std = AVec::from(&std[..]);
            pop.noisy = pop.noise_std.iter().any(|&s| s != 0.0);
            pop.rng = rng;
            for (k, &f) in forced.iter().enumerate() {
                if f == 1 {
                    pop.forced_flag[k] = true;
                    pop.forced.push(k as u32);
                }
            }
            net.syn[p][..n].copy_from_slice(&syn);
            net.traces[p][..n].copy_from_slice(&tr);
        }
        for q in 0..net.projs.len() {
            let (pre, post) = (net.projs[q].pre, net.projs[q].post);
            let (n_pre, n_post) = (net.pops[pre].n, net.pops[post].n);
            let exists = match r.u8("connection mask flag")? {
                0 => None,
                1 => {
                    let raw = r.raw("connection mask", n_pre * n_post)?;
                    if raw.iter().any(|&x| x > 1) {
                        return Err(StateError::Malformed("connection mask not 0/1".into()));
                    }
                    Some(raw.iter().map(|&x| x == 1).collect::<Vec<bool>>())
                }
                x => return Err(StateError::Malformed(format!("connection mask flag {x}"))),
            };
            let pc = &cfg.projections[&net.projs[q].name];
            if exists.is_none() != (pc.connection_probability >= 1.0) {
                return Err(StateError::Malformed(format!(
                    "projection {}: connection mask does not match its probability",
                    net.projs[q].name
                )));
            }
            let rule = Rule::of(&cfg, pc);
            net.projs[q].engine = match engine {
                Engine::Dense => EngineImpl::Dense(DenseEngine::decode(
                    &mut r,
                    n_pre,
                    n_post,
                    rule,
                    exists.clone(),
                )?),
                Engine::Lazy => EngineImpl::Lazy(LazyEngine::decode(
                    &mut r,
                    t,
                    n_pre,
                    n_post,
                    rule,
                    exists.as_deref(),
                )?),
            };
            net.projs[q].exists = exists;
        }
        r.finish()?;
        Ok(net)
    }

    /// [`Network::decode`], then checks that the state's network has the
    /// shape of `cfg` (same populations, sizes, groups and projections);
    /// the state's own constants are kept.
    pub fn decode_matching(bytes: &[u8], cfg: &NetworkConfig) -> Result<Network, StateError> {
        let net = Self::decode(bytes)?;
        let have = &net.cfg;
        let pa: Vec<&String> = have.populations.keys().collect();
        let pb: Vec<&String> = cfg.populations.keys().collect();
        if pa != pb {
            return Err(StateError::ShapeMismatch(format!(
                "populations {pa:?} in the state, {pb:?} configured"
            )));
        }
        for (name, a) in &have.populations {
            let b = &cfg.populations[name];
            if a.size != b.size {
                return Err(StateError::ShapeMismatch(format!(
                    "population {name} has {} neurons in the state, {} configured",
                    a.size, b.size
                )));
            }
            if a.group_names != b.group_names || a.group_sizes != b.group_sizes {
                return Err(StateError::ShapeMismatch(format!(
                    "population {name} has groups {:?} {:?} in the state, {:?} {:?} configured",
                    a.group_names, a.group_sizes, b.group_names, b.group_sizes
                )));
            }
        }
        let qa: Vec<&String> = have.projections.keys().collect();
        let qb: Vec<&String> = cfg.projections.keys().collect();
        if qa != qb {
            return Err(StateError::ShapeMismatch(format!(
                "projections {qa:?} in the state, {qb:?} configured"
            )));
        }
        for (name, a) in &have.projections {
            let b = &cfg.projections[name];
            if a.pre != b.pre
                || a.post != b.post
                || a.connection_probability != b.connection_probability
            {
                return Err(StateError::ShapeMismatch(format!(
                    "projection {name} is {}->{} (p = {}) in the state, {}->{} (p = {}) configured",
                    a.pre,
                    a.post,
                    a.connection_probability,
                    b.pre,
                    b.post,
                    b.connection_probability
                )));
            }
        }
        Ok(net)
    }
}

per_isa! {
    avx512 ["avx512f"] avx2 ["avx2"]
    /// [`Network::step_inner`] on the best instruction set the CPU has.
    fn step(net: &mut Network)
    |V| { net.step_inner() }
}
