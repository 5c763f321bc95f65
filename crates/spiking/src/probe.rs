//! Single-neuron and single-synapse protocols run through the real
//! [`Network`] code path (used by `snn-nav probe` and the reference tests).

use std::collections::BTreeMap;

use crate::config::{
    DopamineConfig, IzhikevichParams, NetworkConfig, PlasticityConfig, PopulationConfig,
    ProjectionConfig,
};
use crate::{ConfigError, Engine, InputError, Network, NeuronId};

/// Why a probe could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProbeError {
    /// The probe's network is invalid (bad neuron parameters).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// An input was refused (a non-finite or out-of-range current).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The protocol itself is invalid.
    #[error("{0}")]
    Protocol(String),
}

/// Longest probe accepted (ms).
pub const MAX_PROBE_MS: u64 = 100_000_000;

fn population(size: i64, iz: IzhikevichParams, v_init: f64, group: &str) -> PopulationConfig {
    PopulationConfig {
        size,
        izhikevich: iz,
        v_init,
        group_names: vec![group.to_owned()],
        group_sizes: vec![size],
    }
}

/// The spike times (ms; a spike of step k is stamped k + 1) of one neuron
/// with parameters `iz`, starting at `v = v0`, `u = b × v0`, under a
/// constant current for `duration_ms` steps.
pub fn neuron_spike_train(
    iz: IzhikevichParams,
    v0: f64,
    current: f64,
    duration_ms: u64,
    engine: Engine,
) -> Result<Vec<u64>, ProbeError> {
    if duration_ms > MAX_PROBE_MS {
        return Err(ProbeError::Protocol(format!(
            "duration must be at most {MAX_PROBE_MS} ms, got {duration_ms}"
        )));
    }
    let mut populations = BTreeMap::new();
    populations.insert("neuron".to_owned(), population(1, iz, v0, "neuron"));
    let cfg = NetworkConfig {
        populations,
        projections: BTreeMap::new(),
        plasticity: PlasticityConfig::TABLE_2,
        dopamine: DopamineConfig::TABLE_2,
        learning_rate: 1.0,
    };
    let mut net = Network::with_engine(&cfg, 0, engine)?;
    let g = net.group("neuron").expect("built above");
    net.set_group_current(g, current)?;
    let mut out = Vec::new();
    for _ in 0..duration_ms {
        if !net.step().is_empty() {
            out.push(net.time_ms());
        }
    }
    Ok(out)
}

/// A single-synapse protocol.
#[derive(Debug, Clone, PartialEq)]
pub struct SynapseProtocol {
    /// Steps in which the presynaptic neuron fires (ms, ascending).
    pub pre_ms: Vec<u64>,
    /// Steps in which the postsynaptic neuron fires (ms, ascending).
    pub post_ms: Vec<u64>,
    /// Steps before which a reward is given (ms, ascending).
    pub reward_ms: Vec<u64>,
    /// Steps before which a punishment is given (ms, ascending).
    pub punish_ms: Vec<u64>,
    /// Last step (the trajectory covers steps 0..=duration_ms).
    pub duration_ms: u64,
    /// Reward value (Table 2: +1).
    pub reward: f64,
    /// Punishment value (Table 2: −1).
    pub punishment: f64,
    /// Plasticity constants.
    pub plasticity: PlasticityConfig,
    /// Dopamine constants.
    pub dopamine: DopamineConfig,
    /// Initial weight and bounds.
    pub w_init: f64,
    /// Lower weight bound.
    pub w_min: f64,
    /// Upper weight bound.
    pub w_max: f64,
    /// Learning rate.
    pub learning_rate: f64,
}

impl SynapseProtocol {
    /// The reference protocol's constants (Table 2) with the given spikes.
    pub fn table_2(pre_ms: Vec<u64>, post_ms: Vec<u64>, duration_ms: u64) -> Self {
        SynapseProtocol {
            pre_ms,
            post_ms,
            reward_ms: Vec::new(),
            punish_ms: Vec::new(),
            duration_ms,
            reward: 1.0,
            punishment: -1.0,
            plasticity: PlasticityConfig::TABLE_2,
            dopamine: DopamineConfig::TABLE_2,
            w_init: 1.0,
            w_min: 0.0,
            w_max: 4.0,
            learning_rate: 1.0,
        }
    }
}

/// A synapse's state after each step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SynapseTrajectory {
    /// Step index t (ms).
    pub t_ms: Vec<u64>,
    /// Weight after step t.
    pub w: Vec<f64>,
    /// Eligibility after step t.
    pub eligibility: Vec<f64>,
    /// Dopamine after step t.
    pub dopamine: Vec<f64>,
}

fn check_times(name: &str, v: &[u64], duration: u64) -> Result<(), ProbeError> {
    for w in v.windows(2) {
        if w[1] <= w[0] {
            return Err(ProbeError::Protocol(format!(
                "{name} must be strictly ascending, got {} then {}",
                w[0], w[1]
            )));
        }
    }
    if let Some(&last) = v.last()
        && last > duration
    {
        return Err(ProbeError::Protocol(format!(
            "{name} time {last} is after the end ({duration} ms)"
        )));
    }
    Ok(())
}

/// Runs one plastic synapse (gain 0, so the two neurons fire only when
/// forced) through the network's real step.
pub fn synapse_trajectory(
    p: &SynapseProtocol,
    engine: Engine,
) -> Result<SynapseTrajectory, ProbeError> {
    if p.duration_ms > MAX_PROBE_MS {
        return Err(ProbeError::Protocol(format!(
            "duration must be at most {MAX_PROBE_MS} ms, got {}",
            p.duration_ms
        )));
    }
    check_times("pre spike", &p.pre_ms, p.duration_ms)?;
    check_times("post spike", &p.post_ms, p.duration_ms)?;
    check_times("reward", &p.reward_ms, p.duration_ms)?;
    check_times("punishment", &p.punish_ms, p.duration_ms)?;
    let iz = IzhikevichParams::REGULAR_SPIKING;
    let mut populations = BTreeMap::new();
    populations.insert("pre".to_owned(), population(1, iz, -65.0, "pre"));
    populations.insert("post".to_owned(), population(1, iz, -65.0, "post"));
    let mut projections = BTreeMap::new();
    projections.insert(
        "synapse".to_owned(),
        ProjectionConfig {
            pre: "pre".into(),
            post: "post".into(),
            connection_probability: 1.0,
            w_init: p.w_init,
            w_min: p.w_min,
            w_max: p.w_max,
            plastic: true,
            gain: 0.0,
        },
    );
    let cfg = NetworkConfig {
        populations,
        projections,
        plasticity: p.plasticity.clone(),
        dopamine: p.dopamine.clone(),
        learning_rate: p.learning_rate,
    };
    let mut net = Network::with_engine(&cfg, 0, engine)?;
    let pre = NeuronId {
        population: net.population("pre").expect("built above"),
        index: 0,
    };
    let post = NeuronId {
        population: net.population("post").expect("built above"),
        index: 0,
    };
    let syn = net.projection("synapse").expect("built above");
    let n = p.duration_ms as usize + 1;
    let mut out = SynapseTrajectory {
        t_ms: Vec::with_capacity(n),
        w: Vec::with_capacity(n),
        eligibility: Vec::with_capacity(n),
        dopamine: Vec::with_capacity(n),
    };
    let (mut ip, mut iq, mut ir, mut iu) = (0, 0, 0, 0);
    for t in 0..=p.duration_ms {
        if p.reward_ms.get(ir) == Some(&t) {
            net.reward(p.reward)?;
            ir += 1;
        }
        if p.punish_ms.get(iu) == Some(&t) {
            net.reward(p.punishment)?;
            iu += 1;
        }
        if p.pre_ms.get(ip) == Some(&t) {
            net.force_spike(pre)?;
            ip += 1;
        }
        if p.post_ms.get(iq) == Some(&t) {
            net.force_spike(post)?;
            iq += 1;
        }
        let fired = net.step().len();
        let expected = (ip > 0 && p.pre_ms[ip - 1] == t) as usize
            + (iq > 0 && p.post_ms[iq - 1] == t) as usize;
        if fired != expected {
            return Err(ProbeError::Protocol(format!(
                "step {t}: {fired} spikes, {expected} forced (the neurons fired on their own)"
            )));
        }
        out.t_ms.push(t);
        out.w.push(net.weights(syn)?[0]);
        out.eligibility.push(net.eligibility(syn)?[0]);
        out.dopamine.push(net.dopamine());
    }
    Ok(out)
}

/// The benchmark protocol's network: [`NetworkConfig::scaled`] with each
/// sensory neuron driven by a constant current drawn once from U(6, 16)
/// and each motor neuron by 4, all with Gaussian noise of std 3 drawn every
/// ms. Run it with [`run_benchmark_protocol`].
pub fn benchmark_network(
    n_sensory: i64,
    n_motor: i64,
    seed: u64,
    engine: Engine,
) -> Result<Network, ProbeError> {
    benchmark_network_with_gain(n_sensory, n_motor, 1.0, seed, engine)
}

/// [`benchmark_network`] with another synaptic gain (the scaling benchmark
/// uses `100 / n_sensory` to keep the motor neurons' input, and so their
/// rate, as in the paper's network).
pub fn benchmark_network_with_gain(
    n_sensory: i64,
    n_motor: i64,
    gain: f64,
    seed: u64,
    engine: Engine,
) -> Result<Network, ProbeError> {
    use rand::{Rng, SeedableRng};
    let mut cfg = NetworkConfig::scaled(n_sensory, n_motor);
    for p in cfg.projections.values_mut() {
        p.gain = gain;
    }
    let mut net = Network::with_engine(&cfg, seed, engine)?;
    let sensory = net.population("sensory").expect("scaled() has it");
    let motor = net.population("motor").expect("scaled() has it");
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed ^ 0xB0B);
    let drive: Vec<f64> = (0..n_sensory)
        .map(|_| 6.0 + 10.0 * rng.random::<f64>())
        .collect();
    net.set_neuron_currents(sensory, &drive)?;
    net.set_neuron_currents(motor, &vec![4.0; n_motor as usize])?;
    net.set_noise(
        sensory,
        crate::Noise {
            mean: 0.0,
            std: 3.0,
        },
    )?;
    net.set_noise(
        motor,
        crate::Noise {
            mean: 0.0,
            std: 3.0,
        },
    )?;
    Ok(net)
}

/// Runs `ms` steps of the benchmark protocol: a reward of +1 before every
/// step t with t mod 1000 = 500 (once per simulated second).
pub fn run_benchmark_protocol(net: &mut Network, ms: u64) {
    for _ in 0..ms {
        if net.time_ms() % 1000 == 500 {
            net.reward(1.0).expect("finite reward");
        }
        net.step();
    }
}
