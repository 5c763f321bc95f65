//! The event-driven (lazy) synapse engine.
//!
//! # Scheme
//! Between two spikes that touch a synapse, its eligibility `e` only decays
//! (× D at each weight update, D = `eligibility_decay`) and its weight only
//! moves by `inc_k × e_k` at each update k, `inc_k = rate × DA_k` (0 when
//! frozen). So a synapse last brought up to date just before update m can be
//! brought to just before update n in one go:
//!
//! ```text
//! S(m, n) = Σ_{k=m}^{n-1} inc_k D^(k−m)        e ← e × D^(n−m)
//! w ← clip(w + e × S(m, n), w_min, w_max)
//! ```
//!
//! Clipping once at the end equals clipping at every update as long as all
//! increments `inc_k × e` of the segment have the same sign: `e` is fixed in
//! the segment, and the engine forces a full synchronisation before an
//! update whose `inc` has the opposite sign of an earlier nonzero `inc` still
//! inside an open segment (a reward that flips the sign of dopamine).
//!
//! `S` comes from a prefix sum over the current window of W ≤ 64 updates,
//! `G[k] = Σ_{l<k} inc_l D^l` (relative to the window start),
//! `S(m, n) = (G[n] − G[m]) × D^(−m)`; every W updates all synapses are
//! synchronised and the window restarts, which bounds the cancellation error
//! of `G[n] − G[m]` to a factor ≤ D^(−W) ≈ 27 ulp of the sum (Table 2), and
//! bounds how long an untouched eligibility goes without being decayed (and
//! flushed, see [`crate::engine::FLUSH_BELOW`]).
//!
//! Each synapse's "last synchronised" update is the later of its row's
//! (presynaptic neuron's) and its column's (postsynaptic neuron's), kept
//! per row and per column together with their `G` and `D^(−m)`, so a row
//! touch reads only contiguous memory and needs no gather.
//!
//! A post spike touches its column (LTP), a pre spike its row (LTD, and the
//! row's weights are delivered to the postsynaptic currents). Synapses are
//! stored row-major in blocks of 4 postsynaptic neurons, `[w × 4, e × 4]`
//! per 64-byte line, so a row is contiguous and a column touch reads one
//! line per synapse.
//!
//! The result equals the dense reference up to rounding (the products and
//! sums are formed in another order): weights agree to ~1e-14 relative, and
//! spike trains are identical unless a membrane potential lands within that
//! distance of threshold.

use crate::StateError;
use crate::engine::{Rule, SynapseEngine, flush};
use crate::state::{Reader, Writer};

/// Width of a block (postsynaptic neurons per 64-byte line).
pub(crate) const LANE: usize = 4;
/// Largest synchronisation window, in weight updates.
const MAX_WINDOW: usize = 64;

/// Rounds `n` up to a multiple of [`LANE`].
pub(crate) fn padded(n: usize) -> usize {
    n.div_ceil(LANE) * LANE
}

/// Per-row or per-column synchronisation marks.
#[derive(Debug, Clone)]
struct Marks {
    /// Update index (relative to the window start) up to which the line is
    /// synchronised.
    m: Vec<u32>,
    /// `G[m]`.
    g: Vec<f64>,
    /// `D^(−m)`.
    p: Vec<f64>,
}

impl Marks {
    fn new(n: usize) -> Self {
        Marks {
            m: vec![0; n],
            g: vec![0.0; n],
            p: vec![1.0; n],
        }
    }
    fn set_all(&mut self, m: u32, g: f64, p: f64) {
        self.m.fill(m);
        self.g.fill(g);
        self.p.fill(p);
    }
}

/// The window's tables.
#[derive(Debug, Clone)]
struct Window {
    /// Updates per window.
    len: u32,
    /// Updates done in this window.
    k: u32,
    /// Updates done before this window.
    base: u64,
    /// `G[0..=k]`.
    g: Vec<f64>,
    /// `D^k`.
    pw: Vec<f64>,
    /// `D^(−k)`.
    pinv: Vec<f64>,
    /// Sign of the nonzero increments in open segments (0: none).
    sign: i8,
}

/// See the module documentation.
#[derive(Debug, Clone)]
pub(crate) struct LazyEngine {
    n_pre: usize,
    n_post: usize,
    nb: usize,
    rule: Rule,
    /// Block `(i, b)` at `(i × nb + b) × 8`: `w[4]` then `e[4]`.
    syn: Vec<f64>,
    /// 1.0 where a synapse exists, 0.0 elsewhere, layout `i × nb × 4 + j`;
    /// `None` when all-to-all.
    present: Option<Vec<f64>>,
    rows: Marks,
    cols: Marks,
    win: Window,
    zeros: Vec<f64>,
}

fn window_len(decay: f64) -> u32 {
    if decay >= 1.0 {
        return MAX_WINDOW as u32;
    }
    // Keep D^W ≥ 1e-24 so that D^(−W) stays well inside f64's range.
    let w = ((1e-24f64).ln() / decay.ln()).floor();
    w.clamp(1.0, MAX_WINDOW as f64) as u32
}

impl LazyEngine {
    pub(crate) fn new(
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        w_init: f64,
        exists: Option<&[bool]>,
    ) -> Self {
        let nb = padded(n_post) / LANE;
        let mut syn = vec![0.0; n_pre * nb * 2 * LANE];
        let present = exists.map(|m| {
            let mut p = vec![0.0; n_pre * nb * LANE];
            for i in 0..n_pre {
                for j in 0..n_post {
                    if m[i * n_post + j] {
                        p[i * nb * LANE + j] = 1.0;
                    }
                }
            }
            p
        });
        for i in 0..n_pre {
            for j in 0..n_post {
                if exists.is_none_or(|m| m[i * n_post + j]) {
                    syn[slot(nb, i, j)] = w_init;
                }
            }
        }
        Self::assemble(n_pre, n_post, rule, syn, present)
    }

    fn assemble(
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        syn: Vec<f64>,
        present: Option<Vec<f64>>,
    ) -> Self {
        let nb = padded(n_post) / LANE;
        let len = window_len(rule.decay);
        let mut pw = vec![1.0; len as usize + 1];
        for k in 1..pw.len() {
            pw[k] = pw[k - 1] * rule.decay;
        }
        let pinv = pw.iter().map(|p| 1.0 / p).collect();
        LazyEngine {
            n_pre,
            n_post,
            nb,
            rule,
            syn,
            present,
            rows: Marks::new(n_pre),
            cols: Marks::new(nb * LANE),
            win: Window {
                len,
                k: 0,
                base: 0,
                g: vec![0.0; len as usize + 1],
                pw,
                pinv,
                sign: 0,
            },
            zeros: vec![0.0; nb * LANE],
        }
    }

    pub(crate) fn decode(
        r: &mut Reader,
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        exists: Option<&[bool]>,
    ) -> Result<Self, StateError> {
        let nb = padded(n_post) / LANE;
        let base = r.u64("lazy window base")?;
        let k = r.u32("lazy window position")?;
        let sign = r.u8("lazy segment sign")? as i8;
        let mut e = LazyEngine::new(n_pre, n_post, rule, 0.0, exists);
        if k >= e.win.len {
            return Err(StateError::Malformed(format!(
                "lazy window position {k} is not below the window length {}",
                e.win.len
            )));
        }
        if !(-1..=1).contains(&sign) {
            return Err(StateError::Malformed(format!("lazy segment sign {sign}")));
        }
        let g = r.f64s("lazy prefix sums", k as usize + 1)?;
        if g.iter().any(|x| !x.is_finite()) || g[0] != 0.0 {
            return Err(StateError::Malformed(
                "lazy prefix sums are not finite".into(),
            ));
        }
        let row_m = r.u32s("lazy row marks", n_pre)?;
        let col_m = r.u32s("lazy column marks", nb * LANE)?;
        if row_m.iter().chain(&col_m).any(|&m| m > k) {
            return Err(StateError::Malformed(
                "lazy synchronisation mark past the present".into(),
            ));
        }
        let syn = r.f64s("lazy synapses", n_pre * nb * 2 * LANE)?;
        e.win.base = base;
        e.win.k = k;
        e.win.sign = sign;
        e.win.g[..=k as usize].copy_from_slice(&g);
        for (marks, ms) in [(&mut e.rows, row_m), (&mut e.cols, col_m)] {
            for (idx, m) in ms.into_iter().enumerate() {
                marks.m[idx] = m;
                marks.g[idx] = e.win.g[m as usize];
                marks.p[idx] = e.win.pinv[m as usize];
            }
        }
        e.syn = syn;
        let (w, el) = (e.weights(), e.eligibility());
        crate::engine::check_weights(&w, &el, &rule, exists)?;
        for i in 0..n_pre {
            for j in n_post..nb * LANE {
                let s = slot(nb, i, j);
                if e.syn[s] != 0.0 || e.syn[s + LANE] != 0.0 {
                    return Err(StateError::Malformed("lazy padding is not zero".into()));
                }
            }
        }
        Ok(e)
    }

    /// Brings every synapse up to the present.
    fn full_sync(&mut self) {
        let kk = self.win.k;
        for i in 0..self.n_pre {
            match &self.present {
                None => touch_row::<false, false, false>(
                    &mut self.syn,
                    None,
                    &mut self.rows,
                    &self.cols,
                    &self.win,
                    &self.rule,
                    self.nb,
                    i,
                    &self.zeros,
                    &mut [],
                ),
                Some(p) => touch_row::<false, false, true>(
                    &mut self.syn,
                    Some(p),
                    &mut self.rows,
                    &self.cols,
                    &self.win,
                    &self.rule,
                    self.nb,
                    i,
                    &self.zeros,
                    &mut [],
                ),
            }
        }
        let k = kk as usize;
        self.cols.set_all(kk, self.win.g[k], self.win.pinv[k]);
        self.win.sign = 0;
    }

    /// The synapse (i, j) brought to the present, without storing it.
    fn synced(&self, i: usize, j: usize) -> (f64, f64) {
        let s = slot(self.nb, i, j);
        let (w, e) = (self.syn[s], self.syn[s + LANE]);
        let present = self
            .present
            .as_ref()
            .is_none_or(|p| p[i * self.nb * LANE + j] != 0.0);
        let (m, gm, pm) = if self.cols.m[j] > self.rows.m[i] {
            (self.cols.m[j], self.cols.g[j], self.cols.p[j])
        } else {
            (self.rows.m[i], self.rows.g[i], self.rows.p[i])
        };
        advance(
            w,
            e,
            m == self.win.k,
            gm,
            pm,
            &self.win,
            &self.rule,
            present,
        )
    }
}

#[inline(always)]
fn slot(nb: usize, i: usize, j: usize) -> usize {
    (i * nb + j / LANE) * 2 * LANE + j % LANE
}

/// One synapse from mark (m, G[m], D^(−m)) to the present.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance(
    w: f64,
    e: f64,
    at_present: bool,
    gm: f64,
    pm: f64,
    win: &Window,
    rule: &Rule,
    present: bool,
) -> (f64, f64) {
    let k = win.k as usize;
    let s = (win.g[k] - gm) * pm;
    let wn = (w + e * s).max(rule.w_min).min(rule.w_max);
    let w = if present { wn } else { w };
    let e = if at_present {
        e
    } else {
        flush(e * (win.pw[k] * pm))
    };
    (w, e)
}

/// Row touch: brings row `i` to the present; with `LTD` adds
/// `a_minus × x_post_j`; with `DELIVER` adds `gain × w` to `syn`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn touch_row<const LTD: bool, const DELIVER: bool, const MASKED: bool>(
    syn_store: &mut [f64],
    present: Option<&[f64]>,
    rows: &mut Marks,
    cols: &Marks,
    win: &Window,
    rule: &Rule,
    nb: usize,
    i: usize,
    x_post: &[f64],
    syn: &mut [f64],
) {
    let kk = win.k;
    let k = kk as usize;
    let gn = win.g[k];
    let pwn = win.pw[k];
    let (rm, rg, rp) = (rows.m[i], rows.g[i], rows.p[i]);
    let n = nb * LANE;
    let row = &mut syn_store[i * nb * 2 * LANE..(i + 1) * nb * 2 * LANE];
    let (cm, cg, cp) = (&cols.m[..n], &cols.g[..n], &cols.p[..n]);
    let xp = &x_post[..n];
    let pres: &[f64] = match present {
        Some(p) if MASKED => &p[i * n..(i + 1) * n],
        _ => &[],
    };
    let (wmin, wmax, am, gain) = (rule.w_min, rule.w_max, rule.a_minus, rule.gain);
    for (b, blk) in row.chunks_exact_mut(2 * LANE).enumerate() {
        for l in 0..LANE {
            let j = b * LANE + l;
            let newer = cm[j] > rm;
            let m = if newer { cm[j] } else { rm };
            let gm = if newer { cg[j] } else { rg };
            let pm = if newer { cp[j] } else { rp };
            let at_present = m == kk;
            let s = (gn - gm) * pm;
            let w0 = blk[l];
            let e0 = blk[LANE + l];
            let mut w = (w0 + e0 * s).max(wmin).min(wmax);
            if MASKED && pres[j] == 0.0 {
                w = w0;
            }
            let decayed = e0 * (pwn * pm);
            let decayed = if decayed.abs() < crate::engine::FLUSH_BELOW {
                0.0
            } else {
                decayed
            };
            let mut e = if at_present { e0 } else { decayed };
            if LTD {
                if MASKED {
                    e = e + am * xp[j] * pres[j];
                } else {
                    e = e + am * xp[j];
                }
            }
            blk[l] = w;
            blk[LANE + l] = e;
            if DELIVER {
                syn[j] += gain * w;
            }
        }
    }
    rows.m[i] = kk;
    rows.g[i] = gn;
    rows.p[i] = win.pinv[k];
}

impl LazyEngine {
    #[inline(always)]
    fn touch_col(&mut self, j: usize, x_pre: &[f64]) {
        let kk = self.win.k;
        let k = kk as usize;
        let (cm, cg, cp) = (self.cols.m[j], self.cols.g[j], self.cols.p[j]);
        let nb = self.nb;
        let rule = self.rule;
        let base = (j / LANE) * 2 * LANE + j % LANE;
        let stride = nb * 2 * LANE;
        let pstride = nb * LANE;
        for i in 0..self.n_pre {
            let s = base + i * stride;
            let newer = self.rows.m[i] > cm;
            let m = if newer { self.rows.m[i] } else { cm };
            let gm = if newer { self.rows.g[i] } else { cg };
            let pm = if newer { self.rows.p[i] } else { cp };
            let pres = self.present.as_ref().map_or(1.0, |p| p[i * pstride + j]);
            let (w, mut e) = advance(
                self.syn[s],
                self.syn[s + LANE],
                m == kk,
                gm,
                pm,
                &self.win,
                &rule,
                pres != 0.0,
            );
            if self.present.is_some() {
                e = e + rule.a_plus * x_pre[i] * pres;
            } else {
                e = e + rule.a_plus * x_pre[i];
            }
            self.syn[s] = w;
            self.syn[s + LANE] = e;
        }
        self.cols.m[j] = kk;
        self.cols.g[j] = self.win.g[k];
        self.cols.p[j] = self.win.pinv[k];
    }

    fn rows_pass(&mut self, pre: &[u32], x_post: &[f64], syn: &mut [f64], ltd: bool) {
        for &i in pre {
            let i = i as usize;
            macro_rules! go {
                ($ltd:literal, $mask:literal, $p:expr) => {
                    touch_row::<$ltd, true, $mask>(
                        &mut self.syn,
                        $p,
                        &mut self.rows,
                        &self.cols,
                        &self.win,
                        &self.rule,
                        self.nb,
                        i,
                        x_post,
                        syn,
                    )
                };
            }
            match (&self.present, ltd) {
                (None, true) => go!(true, false, None),
                (None, false) => go!(false, false, None),
                (Some(p), true) => go!(true, true, Some(p)),
                (Some(p), false) => go!(false, true, Some(p)),
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn rows_pass_avx2(e: &mut LazyEngine, pre: &[u32], x_post: &[f64], syn: &mut [f64], ltd: bool) {
    e.rows_pass(pre, x_post, syn, ltd)
}

impl SynapseEngine for LazyEngine {
    fn pair_and_transmit(
        &mut self,
        pre: &[u32],
        post: &[u32],
        x_pre: &[f64],
        x_post: &[f64],
        syn: &mut [f64],
    ) {
        let plastic = self.rule.plastic;
        if plastic {
            for &j in post {
                self.touch_col(j as usize, x_pre);
            }
        }
        if pre.is_empty() {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports the features the function enables.
                unsafe { rows_pass_avx2(self, pre, x_post, syn, plastic) };
                return;
            }
        }
        self.rows_pass(pre, x_post, syn, plastic);
    }

    fn update(&mut self, inc: Option<f64>) {
        if !self.rule.plastic {
            return;
        }
        let inc = inc.unwrap_or(0.0);
        let sign: i8 = if inc > 0.0 {
            1
        } else if inc < 0.0 {
            -1
        } else {
            0
        };
        if sign != 0 && self.win.sign != 0 && sign != self.win.sign {
            self.full_sync();
        }
        if sign != 0 {
            self.win.sign = sign;
        }
        let k = self.win.k as usize;
        self.win.g[k + 1] = self.win.g[k] + inc * self.win.pw[k];
        self.win.k += 1;
        if self.win.k == self.win.len {
            self.full_sync();
            self.win.base += self.win.len as u64;
            self.win.k = 0;
            self.win.g[0] = 0.0;
            self.rows.set_all(0, 0.0, 1.0);
            self.cols.set_all(0, 0.0, 1.0);
            self.win.sign = 0;
        }
    }

    fn weights(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.n_pre * self.n_post);
        for i in 0..self.n_pre {
            for j in 0..self.n_post {
                out.push(self.synced(i, j).0);
            }
        }
        out
    }

    fn eligibility(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.n_pre * self.n_post);
        for i in 0..self.n_pre {
            for j in 0..self.n_post {
                out.push(self.synced(i, j).1);
            }
        }
        out
    }

    fn encode(&self, w: &mut Writer) {
        w.u64(self.win.base);
        w.u32(self.win.k);
        w.u8(self.win.sign as u8);
        w.f64s(&self.win.g[..=self.win.k as usize]);
        w.u32s(&self.rows.m);
        w.u32s(&self.cols.m);
        w.f64s(&self.syn);
    }
}
