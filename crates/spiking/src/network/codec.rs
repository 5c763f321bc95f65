//! The network state: [`Network::encode`] and [`Network::decode`] (the
//! format is in the crate documentation).

use super::input::{check_current, check_noise, check_rate};
use super::{EngineImpl, Learning, Network, Noise, STATE_KIND, STATE_VERSION};
use crate::StateError;
use crate::config::NetworkConfig;
use crate::engine::{DenseEngine, Engine, Rule};
use crate::lazy::LazyEngine;
use crate::rng::{LANES, NormalStream};
use crate::simd::AVec;
use crate::state::{Reader, Writer};

impl Network {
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
        let cfg = read_config(&mut r, payload.len())?;
        let h = Header::read(&mut r, &cfg)?;
        let mut net = Network::build(
            &cfg,
            h.seed,
            h.engine,
            Some(vec![None; cfg.projections.len()]),
        );
        net.t = h.t;
        net.da = h.da;
        net.learning = h.learning;
        net.counts_since = h.counts_since;
        for c in net.counts.iter_mut() {
            *c = r.u64("group counts")?;
        }
        for p in 0..net.pops.len() {
            net.read_population(&mut r, p)?;
        }
        for q in 0..net.projs.len() {
            net.read_projection(&mut r, q)?;
        }
        r.finish()?;
        Ok(net)
    }

    /// Population `p`'s neurons and noise generator, checked.
    fn read_population(&mut self, r: &mut Reader, p: usize) -> Result<(), StateError> {
        let n = self.pops[p].n;
        let name = self.pops[p].name.clone();
        let v = r.f64s("v", n)?;
        let u = r.f64s("u", n)?;
        let drive = r.f64s("drive", n)?;
        let syn = r.f64s("pending synaptic input", n)?;
        let mean = r.f64s("noise mean", n)?;
        let std = r.f64s("noise std", n)?;
        let tr = r.f64s("traces", n)?;
        let forced = r.raw("forced spikes", n)?;
        let bad = |what: &str| StateError::Malformed(format!("population {name}: {what}"));
        let refused = |source| StateError::Value {
            population: Some(name.clone()),
            source,
        };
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
            check_current(|| "drive".into(), drive[k]).map_err(refused)?;
            check_noise(
                "neuron",
                Noise {
                    mean: mean[k],
                    std: std[k],
                },
            )
            .map_err(refused)?;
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
        let pop = &mut self.pops[p];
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
        self.syn[p][..n].copy_from_slice(&syn);
        self.traces[p][..n].copy_from_slice(&tr);
        Ok(())
    }

    /// Projection `q`'s connection mask and engine state, checked.
    fn read_projection(&mut self, r: &mut Reader, q: usize) -> Result<(), StateError> {
        let (pre, post) = (self.projs[q].pre, self.projs[q].post);
        let (n_pre, n_post) = (self.pops[pre].n, self.pops[post].n);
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
        let pc = &self.cfg.projections[&self.projs[q].name];
        if exists.is_none() != (pc.connection_probability >= 1.0) {
            return Err(StateError::Malformed(format!(
                "projection {}: connection mask does not match its probability",
                self.projs[q].name
            )));
        }
        let rule = Rule::of(&self.cfg, pc);
        self.projs[q].engine = match self.engine {
            Engine::Dense => {
                EngineImpl::Dense(DenseEngine::decode(r, n_pre, n_post, rule, exists.clone())?)
            }
            Engine::Lazy => EngineImpl::Lazy(LazyEngine::decode(
                r,
                self.t,
                n_pre,
                n_post,
                rule,
                exists.as_deref(),
            )?),
        };
        self.projs[q].exists = exists;
        Ok(())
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

/// The embedded configuration, validated; refuses a payload too short
/// for the arrays it describes before anything is allocated.
fn read_config(r: &mut Reader, payload_len: usize) -> Result<NetworkConfig, StateError> {
    let json = r.bytes("configuration")?;
    let cfg: NetworkConfig = serde_json::from_slice(json).map_err(StateError::ConfigJson)?;
    cfg.validate().map_err(StateError::Config)?;
    let neurons: u64 = cfg.populations.values().map(|p| p.size as u64).sum();
    let slots: u64 = cfg
        .projections
        .values()
        .map(|p| cfg.populations[&p.pre].size as u64 * cfg.populations[&p.post].size as u64)
        .sum();
    let min_bytes = neurons * 57 + slots * 16;
    let left = (payload_len - json.len()) as u64;
    if min_bytes > left {
        return Err(StateError::Truncated {
            what: "network arrays".into(),
            at: json.len() + 8,
            needed: usize::try_from(min_bytes).unwrap_or(usize::MAX),
            left: left as usize,
        });
    }
    Ok(cfg)
}

/// The scalar fields after the configuration.
struct Header {
    seed: u64,
    engine: Engine,
    t: u64,
    da: f64,
    learning: Learning,
    counts_since: u64,
}

impl Header {
    fn read(r: &mut Reader, cfg: &NetworkConfig) -> Result<Header, StateError> {
        let seed = r.u64("seed")?;
        let engine = match r.u8("engine")? {
            0 => Engine::Dense,
            1 => Engine::Lazy,
            x => return Err(StateError::Malformed(format!("unknown engine tag {x}"))),
        };
        super::check_engine(cfg, engine)
            .map_err(|e| StateError::Malformed(format!("engine {engine:?}: {e}")))?;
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
        check_rate(learning).map_err(|source| StateError::Value {
            population: None,
            source,
        })?;
        let counts_since = r.u64("count window start")?;
        if counts_since > t {
            return Err(StateError::Malformed(
                "count window starts in the future".into(),
            ));
        }
        Ok(Header {
            seed,
            engine,
            t,
            da,
            learning,
            counts_since,
        })
    }
}
