//! Synapse engines: the storage and plasticity of one projection.
//!
//! Two implementations of one internal `SynapseEngine` trait exist (see [`Engine`]):
//! - `DenseEngine`, the reference: every synapse is updated at every weight
//!   update, exactly in the canonical per-step order;
//! - `LazyEngine` ([`crate::lazy`]), event driven: a synapse is brought up to
//!   date only when a spike touches it (see that module for the scheme and
//!   its error bound).
//!
//! Both are driven by the network with the same calls in the same order, so
//! they can be compared step by step.

use crate::StateError;
use crate::state::{Reader, Writer};

/// Eligibilities and traces whose magnitude falls below this after a decay
/// are set to exactly 0, so that values left to decay (a silent group for
/// minutes) never become subnormal (most CPUs take a slow path for every
/// operation on a subnormal).
/// Bound: a flushed eligibility e would have changed its weight by at most
/// `rate × max|DA| × |e| / (1 − eligibility_decay)` over all future updates,
/// i.e. ≤ 1.7 × 10⁻²⁰ with the Table 2 constants: less than half an ulp of
/// any weight ≥ 2⁻⁹ (so such weights are bit-unaffected).
pub const FLUSH_BELOW: f64 = 1.0 / 1_180_591_620_717_411_303_424.0; // 2^-70

/// `x` clipped to `[lo, hi]` (x is never NaN here). Written with plain
/// comparisons so that it vectorises; both engines use it.
#[inline(always)]
pub(crate) fn clip(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if x < lo { lo } else { x };
    if x > hi { hi } else { x }
}

/// Applies [`FLUSH_BELOW`].
#[inline(always)]
pub(crate) fn flush(x: f64) -> f64 {
    if x.abs() < FLUSH_BELOW { 0.0 } else { x }
}

/// The constants of one projection's rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rule {
    pub a_plus: f64,
    pub a_minus: f64,
    pub decay: f64,
    pub w_min: f64,
    pub w_max: f64,
    pub gain: f64,
    pub plastic: bool,
    /// Trace decay per step (the lazy engine factorises the traces).
    pub trace_decay: f64,
    /// Whether a spike adds 1 to its trace (`add`) instead of setting it to 1.
    pub trace_add: bool,
    /// Whether updates are zero-sum per presynaptic neuron
    /// ([`Normalization::ZeroSum`](crate::Normalization)).
    pub zero_sum: bool,
}

impl Rule {
    /// The rule of projection `pc` in network `cfg`.
    pub(crate) fn of(cfg: &crate::NetworkConfig, pc: &crate::ProjectionConfig) -> Rule {
        Rule {
            a_plus: cfg.plasticity.a_plus,
            a_minus: cfg.plasticity.a_minus,
            decay: cfg.plasticity.eligibility_decay,
            w_min: pc.w_min,
            w_max: pc.w_max,
            gain: pc.gain,
            plastic: pc.plastic,
            trace_decay: cfg.plasticity.trace_decay_per_ms,
            trace_add: cfg.plasticity.trace_on_spike == crate::TraceMode::Add,
            zero_sum: cfg.plasticity.normalization == crate::Normalization::ZeroSum,
        }
    }
}

/// One side of a projection in a step: its population's neurons that
/// fired (ascending) and their traces before this step's spikes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Side<'a> {
    /// Indices of the neurons that fired, ascending.
    pub fired: &'a [u32],
    /// Every neuron's trace (for the post side, padded with zeros to a
    /// multiple of 8).
    pub trace: &'a [f64],
}

/// One projection's synapses.
pub(crate) trait SynapseEngine {
    /// The pairing of one step and the transmission of its presynaptic
    /// spikes: for each post spike j (ascending) `e_ij += a_plus × x_pre_i`
    /// for all i; then for each pre spike i (ascending) `e_ij += a_minus ×
    /// x_post_j` for all j (plastic projections only); then for each pre
    /// spike i (ascending) `syn_j += gain × w_ij` with the weights as they
    /// stand (before this step's weight update). `x_pre`/`x_post` are the
    /// sides' traces; `syn` is padded to a multiple of 8 with zeros. `t` is
    /// the step's index (the engine is called once per step, with
    /// consecutive `t`).
    fn pair_and_transmit(&mut self, t: u64, pre: Side<'_>, post: Side<'_>, syn: &mut [f64]);
    /// The weight update of a step with `t % period == 0`:
    /// `w ← clip(w + inc × e)` unless `inc` is `None` (frozen), then
    /// `e ← e × decay` in both cases; `t` is the step's index.
    fn update(&mut self, t: u64, inc: Option<f64>);
    /// Learning was just frozen before step `t`: from now on every update
    /// has a zero increment, and weights must stay bit-identical.
    fn freeze(&mut self, _t: u64) {}
    /// Current weights, row-major pre × post (0 where no synapse).
    fn weights(&self) -> Vec<f64>;
    /// Current eligibilities, row-major pre × post.
    fn eligibility(&self) -> Vec<f64>;
    /// Writes the engine's complete state.
    fn encode(&self, w: &mut Writer);
}

/// Which synapse engine a network uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Engine {
    /// The reference: canonical per-step arithmetic on every synapse.
    Dense,
    /// Event driven (the default): synapses are brought up to date when a
    /// spike touches them; same spikes, weights within ~1e-14 relative.
    #[default]
    Lazy,
}

/// The reference engine.
#[derive(Debug, Clone)]
pub(crate) struct DenseEngine {
    n_pre: usize,
    n_post: usize,
    rule: Rule,
    w: Vec<f64>,
    e: Vec<f64>,
    exists: Option<Vec<bool>>,
}

impl DenseEngine {
    /// `w ← clip(w + inc × (e − ē_i))` for every synapse of every row i,
    /// `ē_i` the mean eligibility of row i's synapses (the zero-sum rule).
    fn update_zero_sum(&mut self, inc: f64) {
        let r = self.rule;
        let np = self.n_post;
        for (i, (w, e)) in self
            .w
            .chunks_exact_mut(np)
            .zip(self.e.chunks_exact(np))
            .enumerate()
        {
            let exists = self.exists.as_ref().map(|m| &m[i * np..(i + 1) * np]);
            let (sum, count) = match exists {
                None => (e.iter().sum::<f64>(), np),
                Some(m) => e
                    .iter()
                    .zip(m)
                    .filter(|(_, x)| **x)
                    .fold((0.0, 0), |(s, c), (e, _)| (s + e, c + 1)),
            };
            if count == 0 {
                continue;
            }
            let mean = sum / count as f64;
            for (j, (w, &e)) in w.iter_mut().zip(e).enumerate() {
                if exists.is_none_or(|m| m[j]) {
                    *w = clip(*w + inc * (e - mean), r.w_min, r.w_max);
                }
            }
        }
    }

    pub(crate) fn new(
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        w_init: f64,
        exists: Option<Vec<bool>>,
    ) -> Self {
        let w = match &exists {
            None => vec![w_init; n_pre * n_post],
            Some(m) => m.iter().map(|&x| if x { w_init } else { 0.0 }).collect(),
        };
        DenseEngine {
            n_pre,
            n_post,
            rule,
            w,
            e: vec![0.0; n_pre * n_post],
            exists,
        }
    }

    pub(crate) fn decode(
        r: &mut Reader,
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        exists: Option<Vec<bool>>,
    ) -> Result<Self, StateError> {
        let n = n_pre * n_post;
        let w = r.f64s("dense weights", n)?;
        let e = r.f64s("dense eligibility", n)?;
        check_weights(&w, &e, &rule, exists.as_deref())?;
        Ok(DenseEngine {
            n_pre,
            n_post,
            rule,
            w,
            e,
            exists,
        })
    }
}

/// Checks decoded weights and eligibilities.
pub(crate) fn check_weights(
    w: &[f64],
    e: &[f64],
    rule: &Rule,
    exists: Option<&[bool]>,
) -> Result<(), StateError> {
    for (k, (&w, &e)) in w.iter().zip(e).enumerate() {
        let present = exists.is_none_or(|m| m[k]);
        if present && !(w >= rule.w_min && w <= rule.w_max) {
            return Err(StateError::Malformed(format!(
                "weight {k} is {w}, outside [{}, {}]",
                rule.w_min, rule.w_max
            )));
        }
        if !present && (w != 0.0 || e != 0.0) {
            return Err(StateError::Malformed(format!(
                "absent synapse {k} has weight {w} / eligibility {e}"
            )));
        }
        if !e.is_finite() {
            return Err(StateError::Malformed(format!("eligibility {k} is {e}")));
        }
    }
    Ok(())
}

impl SynapseEngine for DenseEngine {
    fn pair_and_transmit(
        &mut self,
        _t: u64,
        Side {
            fired: pre,
            trace: x_pre,
        }: Side<'_>,
        Side {
            fired: post,
            trace: x_post,
        }: Side<'_>,
        syn: &mut [f64],
    ) {
        let np = self.n_post;
        let r = self.rule;
        if r.plastic {
            for &j in post {
                let j = j as usize;
                for i in 0..self.n_pre {
                    let k = i * np + j;
                    if self.exists.as_ref().is_none_or(|m| m[k]) {
                        self.e[k] += r.a_plus * x_pre[i];
                    }
                }
            }
            for &i in pre {
                let i = i as usize;
                for j in 0..np {
                    let k = i * np + j;
                    if self.exists.as_ref().is_none_or(|m| m[k]) {
                        self.e[k] += r.a_minus * x_post[j];
                    }
                }
            }
        }
        for &i in pre {
            let row = &self.w[i as usize * np..(i as usize + 1) * np];
            for (s, &w) in syn[..np].iter_mut().zip(row) {
                *s += r.gain * w;
            }
        }
    }

    fn update(&mut self, _t: u64, inc: Option<f64>) {
        let r = self.rule;
        if !r.plastic {
            return;
        }
        if let Some(inc) = inc {
            if r.zero_sum {
                self.update_zero_sum(inc);
            } else {
                for (k, (w, &e)) in self.w.iter_mut().zip(&self.e).enumerate() {
                    if self.exists.as_ref().is_none_or(|m| m[k]) {
                        *w = clip(*w + inc * e, r.w_min, r.w_max);
                    }
                }
            }
        }
        for e in &mut self.e {
            *e = flush(*e * r.decay);
        }
    }

    fn weights(&self) -> Vec<f64> {
        self.w.clone()
    }

    fn eligibility(&self) -> Vec<f64> {
        self.e.clone()
    }

    fn encode(&self, w: &mut Writer) {
        w.f64s(&self.w);
        w.f64s(&self.e);
    }
}

#[cfg(test)]
mod tests {
    //! The two engines fed the very same spikes (so that the network's
    //! chaotic amplification of rounding differences plays no part): weights,
    //! eligibilities and delivered currents agree within 1e-9 for long runs.

    use super::*;
    use crate::lazy::{LazyEngine, padded};

    fn side<'a>(fired: &'a [u32], trace: &'a [f64]) -> Side<'a> {
        Side { fired, trace }
    }

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A replayed protocol: the projection, the duration, and as
    /// functions of time the rates (Hz) per pre and post neuron, the reward
    /// schedule and the learning rate (`None`: frozen).
    struct Replay<'a> {
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        exists: Option<Vec<bool>>,
        ms: u64,
        rate_pre: &'a dyn Fn(u64, usize) -> f64,
        rate_post: &'a dyn Fn(u64, usize) -> f64,
        reward: &'a dyn Fn(u64) -> f64,
        learning: &'a dyn Fn(u64) -> Option<f64>,
    }

    /// Runs the protocol on both engines (and on the lazy one's other
    /// instruction sets); returns the largest weight difference.
    fn replay(protocol: Replay) -> f64 {
        let Replay {
            n_pre,
            n_post,
            rule,
            exists,
            ms,
            rate_pre,
            rate_post,
            reward,
            learning,
        } = protocol;
        let mut dense = DenseEngine::new(n_pre, n_post, rule, 1.0, exists.clone());
        let mut lazy = LazyEngine::new(n_pre, n_post, rule, 1.0, exists.as_deref());
        let mut portable = lazy.clone();
        portable.force_portable();
        let mut avx2 = lazy.clone();
        avx2.force_avx2_at_most();
        let mut sd = vec![0.0; padded(n_post)];
        let mut sc = vec![0.0; padded(n_post)];
        let mut rng = Lcg(7);
        let mut x_pre = vec![0.0; n_pre];
        let mut x_post = vec![0.0; padded(n_post)];
        let mut sa = vec![0.0; padded(n_post)];
        let mut sb = vec![0.0; padded(n_post)];
        let mut da: f64 = 0.0;
        let mut worst: f64 = 0.0;
        let mut touches = 0usize;
        for t in 0..ms {
            da = (da + reward(t)).clamp(-1.0, 1.0);
            let pre: Vec<u32> = (0..n_pre)
                .filter(|&i| rng.next() < rate_pre(t, i) / 1000.0)
                .map(|i| i as u32)
                .collect();
            let post: Vec<u32> = (0..n_post)
                .filter(|&j| rng.next() < rate_post(t, j) / 1000.0)
                .map(|j| j as u32)
                .collect();
            touches += pre.len() * n_post + post.len() * n_pre;
            sa.fill(0.0);
            sb.fill(0.0);
            let (p, q) = (side(&pre, &x_pre), side(&post, &x_post));
            dense.pair_and_transmit(t, p, q, &mut sa);
            lazy.pair_and_transmit(t, p, q, &mut sb);
            sc.fill(0.0);
            portable.pair_and_transmit(t, p, q, &mut sc);
            assert!(sb.iter().zip(&sc).all(|(a, b)| a.to_bits() == b.to_bits()));
            sd.fill(0.0);
            avx2.pair_and_transmit(t, p, q, &mut sd);
            assert!(sb.iter().zip(&sd).all(|(a, b)| a.to_bits() == b.to_bits()));
            for j in 0..n_post {
                assert!(
                    (sa[j] - sb[j]).abs() <= 1e-9 * (1.0 + sa[j].abs()),
                    "current {j} at {t}"
                );
            }
            for &i in &pre {
                x_pre[i as usize] = 1.0;
            }
            for &j in &post {
                x_post[j as usize] = 1.0;
            }
            if t.is_multiple_of(5) {
                let inc = learning(t).map(|rate| rate * da);
                dense.update(t, inc);
                lazy.update(t, inc);
                portable.update(t, inc);
                avx2.update(t, inc);
            }
            for x in x_pre.iter_mut().chain(x_post.iter_mut()) {
                *x = flush(*x * 0.99);
            }
            da = flush(da * 0.995);
            if t % 499 == 0 || t == ms - 1 {
                let (wa, wb) = (dense.weights(), lazy.weights());
                let (ea, eb) = (dense.eligibility(), lazy.eligibility());
                let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<u64>>();
                assert!(
                    bits(portable.weights()) == bits(wb.clone()),
                    "SIMD vs portable at {t}"
                );
                assert!(
                    bits(portable.eligibility()) == bits(eb.clone()),
                    "SIMD vs portable at {t}"
                );
                for k in 0..wa.len() {
                    let d = (wa[k] - wb[k]).abs();
                    worst = worst.max(d);
                    assert!(d <= 1e-9, "w[{k}] at {t}: {} vs {}", wa[k], wb[k]);
                    assert!(
                        (ea[k] - eb[k]).abs() <= 1e-9 * (1.0 + ea[k].abs()),
                        "e[{k}] at {t}"
                    );
                }
            }
        }
        assert!(
            touches > 100_000,
            "protocol too quiet: {touches} synapse touches"
        );
        worst
    }

    fn table2(w_min: f64, w_max: f64) -> Rule {
        Rule {
            a_plus: 1.0,
            a_minus: -1.1,
            decay: 0.95,
            w_min,
            w_max,
            gain: 1.0,
            plastic: true,
            trace_decay: 0.99,
            trace_add: false,
            zero_sum: false,
        }
    }

    #[test]
    fn benchmark_like_spikes_for_20_s() {
        let worst = replay(Replay {
            n_pre: 100,
            n_post: 200,
            rule: table2(0.0, 4.0),
            exists: None,
            ms: 20_000,
            rate_pre: &|_, _| 22.0,
            rate_post: &|_, _| 10.0,
            reward: &|t| if t % 1000 == 500 { 1.0 } else { 0.0 },
            learning: &|_| Some(1.0),
        });
        eprintln!("largest weight difference {worst:e}");
    }

    #[test]
    fn robot_like_spikes_for_30_s() {
        // Groups of 25 switch on and off for seconds at a time; motor
        // groups babble; rewards and punishments flip dopamine's sign; the
        // learning rate changes and learning freezes for a while; weights
        // saturate at both bounds.
        let worst = replay(Replay {
            n_pre: 100,
            n_post: 200,
            rule: table2(0.0, 4.0),
            exists: None,
            ms: 30_000,
            rate_pre: &|t, i| {
                let g = i / 25;
                let phase = (t / 1700 + g as u64 * 3) % 5;
                if phase < 2 { 40.0 } else { 0.0 }
            },
            rate_post: &|t, j| {
                if (j < 100) == ((t / 2300) % 2 == 0) {
                    25.0
                } else {
                    3.0
                }
            },
            reward: &|t| match t % 1300 {
                100 => 1.0,
                700 => -1.0,
                900 => 0.4,
                _ => 0.0,
            },
            learning: &|t| match (t / 4000) % 4 {
                1 => None,
                2 => Some(3.0),
                _ => Some(1.0),
            },
        });
        eprintln!("largest weight difference {worst:e}");
    }

    #[test]
    fn sparse_with_tight_bounds_and_odd_sizes() {
        let mut rng = Lcg(3);
        let exists: Vec<bool> = (0..37 * 53).map(|_| rng.next() < 0.4).collect();
        replay(Replay {
            n_pre: 37,
            n_post: 53,
            rule: table2(0.6, 1.3),
            exists: Some(exists),
            ms: 20_000,
            rate_pre: &|t, i| {
                if (t / 900 + i as u64).is_multiple_of(3) {
                    60.0
                } else {
                    5.0
                }
            },
            rate_post: &|_, j| 10.0 + j as f64,
            reward: &|t| match t % 700 {
                50 => 1.0,
                400 => -1.0,
                _ => 0.0,
            },
            learning: &|_| Some(2.0),
        });
    }

    /// One randomised protocol: sizes, rule, bounds, connectivity, spike
    /// rates (bursty, so that columns often spike several times between
    /// two spikes of a row), rewards and punishments, frozen spells. Both
    /// engines see the same spikes; returns the largest weight difference.
    fn pick(rng: &mut Lcg, n: usize) -> usize {
        (rng.next() * n as f64) as usize
    }

    fn differential(seed: u64) -> f64 {
        let mut rng = Lcg(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        let n_pre = 1 + pick(&mut rng, 12);
        let n_post = 1 + pick(&mut rng, 21);
        let (w_min, w_max) = [(0.0, 4.0), (0.9, 1.1), (0.0, 0.05), (0.5, 0.5)][pick(&mut rng, 4)];
        let w_init = [w_min, w_max, 0.5 * (w_min + w_max)][pick(&mut rng, 3)];
        let rule = Rule {
            a_plus: [1.0, 0.6, -0.7, 0.0][pick(&mut rng, 4)],
            a_minus: [-1.1, -0.4, 0.9][pick(&mut rng, 3)],
            decay: [0.95, 0.8, 1.0, 0.99][pick(&mut rng, 4)],
            w_min,
            w_max,
            gain: [1.0, 0.3][pick(&mut rng, 2)],
            plastic: true,
            trace_decay: [0.99, 0.9, 1.0][pick(&mut rng, 3)],
            trace_add: pick(&mut rng, 3) == 0,
            zero_sum: false,
        };
        let period = [5u64, 1, 3][pick(&mut rng, 3)];
        let exists: Option<Vec<bool>> = if pick(&mut rng, 3) == 0 {
            Some(
                (0..n_pre * n_post)
                    .map(|_| pick(&mut rng, 3) != 0)
                    .collect(),
            )
        } else {
            None
        };
        let ms = 2500u64;
        let pre_rate: Vec<f64> = (0..n_pre)
            .map(|_| [0.01, 0.05, 0.3][pick(&mut rng, 3)])
            .collect();
        let post_rate: Vec<f64> = (0..n_post)
            .map(|_| [0.02, 0.2, 0.5][pick(&mut rng, 3)])
            .collect();
        let mut dense = DenseEngine::new(n_pre, n_post, rule, w_init, exists.clone());
        let mut lazy = LazyEngine::new(n_pre, n_post, rule, w_init, exists.as_deref());
        let mut portable = lazy.clone();
        portable.force_portable();
        let mut avx2 = lazy.clone();
        avx2.force_avx2_at_most();
        // The general fold everywhere, also in windows of zero increments
        // (frozen, or no dopamine), where the others take a shortcut.
        let mut general = lazy.clone();
        general.force_general_fold();
        let np = padded(n_post);
        let (mut sa, mut sb, mut sc, mut sd, mut sg) = (
            vec![0.0; np],
            vec![0.0; np],
            vec![0.0; np],
            vec![0.0; np],
            vec![0.0; np],
        );
        let mut x_pre = vec![0.0; n_pre];
        let mut x_post = vec![0.0; np];
        let mut da: f64 = 0.0;
        let mut frozen = false;
        let mut worst: f64 = 0.0;
        // 1e-10, relative to the eligibilities' size where they grow large
        // (no decay and additive traces make them grow without bound).
        let mut tol: f64 = 1e-10;
        for t in 0..ms {
            // Bursts: rates switch on and off every few hundred ms.
            let on = !(t / 300 + seed).is_multiple_of(3);
            match pick(&mut rng, 97) {
                0 => da = (da + 1.0).min(1.0),
                1 => da = (da - 1.0).max(-1.0),
                2 => da = (da + 0.3).min(1.0),
                3 => frozen = !frozen,
                _ => {}
            }
            let pre: Vec<u32> = (0..n_pre)
                .filter(|&i| rng.next() < if on { pre_rate[i] } else { 0.002 })
                .map(|i| i as u32)
                .collect();
            let post: Vec<u32> = (0..n_post)
                .filter(|&j| rng.next() < if on { post_rate[j] } else { 0.01 })
                .map(|j| j as u32)
                .collect();
            for s in [&mut sa, &mut sb, &mut sc, &mut sd, &mut sg] {
                s.fill(0.0);
            }
            let (p, q) = (side(&pre, &x_pre), side(&post, &x_post));
            dense.pair_and_transmit(t, p, q, &mut sa);
            lazy.pair_and_transmit(t, p, q, &mut sb);
            portable.pair_and_transmit(t, p, q, &mut sc);
            avx2.pair_and_transmit(t, p, q, &mut sd);
            general.pair_and_transmit(t, p, q, &mut sg);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
            assert!(
                bits(&sb) == bits(&sc) && bits(&sb) == bits(&sd) && bits(&sb) == bits(&sg),
                "seed {seed} t {t}: paths"
            );
            for j in 0..n_post {
                assert!(
                    (sa[j] - sb[j]).abs() <= tol,
                    "seed {seed} t {t}: current {j}: {} vs {} ({rule:?}, period {period}, {n_pre}x{n_post}, w {w_init})",
                    sa[j],
                    sb[j]
                );
            }
            for &i in &pre {
                let x = &mut x_pre[i as usize];
                *x = if rule.trace_add { *x + 1.0 } else { 1.0 };
            }
            for &j in &post {
                let x = &mut x_post[j as usize];
                *x = if rule.trace_add { *x + 1.0 } else { 1.0 };
            }
            if t % period == 0 {
                let inc = if frozen { None } else { Some(2.0 * da) };
                dense.update(t, inc);
                lazy.update(t, inc);
                portable.update(t, inc);
                avx2.update(t, inc);
                general.update(t, inc);
            }
            for x in x_pre.iter_mut().chain(x_post.iter_mut()) {
                *x = flush(*x * rule.trace_decay);
            }
            da = flush(da * 0.995);
            if t % 97 == 0 || t == ms - 1 {
                let (wa, wb) = (dense.weights(), lazy.weights());
                let (ea, eb) = (dense.eligibility(), lazy.eligibility());
                let big = ea.iter().fold(0.0f64, |m, e| m.max(e.abs()));
                tol = tol.max(1e-11 * big);
                assert!(
                    bits(&wb) == bits(&portable.weights()),
                    "seed {seed} t {t}: paths"
                );
                assert!(
                    bits(&wb) == bits(&avx2.weights()),
                    "seed {seed} t {t}: paths"
                );
                assert!(
                    bits(&eb) == bits(&portable.eligibility()),
                    "seed {seed} t {t}: paths"
                );
                assert!(
                    bits(&wb) == bits(&general.weights())
                        && bits(&eb) == bits(&general.eligibility()),
                    "seed {seed} t {t}: the zero-increment shortcut"
                );
                for k in 0..wa.len() {
                    let d = (wa[k] - wb[k]).abs();
                    worst = worst.max(d);
                    assert!(
                        d <= tol,
                        "seed {seed} t {t}: w[{k}] {} vs {} ({rule:?}, period {period})",
                        wa[k],
                        wb[k]
                    );
                    assert!(
                        (ea[k] - eb[k]).abs() <= 1e-10 * (1.0 + ea[k].abs()),
                        "seed {seed} t {t}: e[{k}] {} vs {}",
                        ea[k],
                        eb[k]
                    );
                }
            }
        }
        worst
    }

    #[test]
    fn randomised_protocols_agree_with_the_dense_engine() {
        crate::lazy::PATHS.with(|p| p.set([0; 3]));
        let mut worst: f64 = 0.0;
        let from = std::env::var("FROM").map_or(0, |s| s.parse().unwrap());
        for seed in from..std::env::var("SEEDS").map_or(48, |s| s.parse().unwrap()) {
            worst = worst.max(differential(seed));
        }
        let [second, slow, restarts] = crate::lazy::PATHS.with(|p| p.get());
        eprintln!(
            "largest weight difference {worst:e}; lines through the second stage {second}, \
             the per-update path {slow}; window restarts {restarts}"
        );
        // The rare paths must have been exercised, by all three engines.
        assert!(second > 100 && slow > 10 && restarts > 100);
    }
}
