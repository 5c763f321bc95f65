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
use crate::engine::{Rule, SynapseEngine, clip, flush};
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
    /// synchronised, as an exact small integer in f64 (so comparisons and
    /// selects vectorise with the f64 data).
    m: Vec<f64>,
    /// `G[m]`.
    g: Vec<f64>,
    /// `D^(−m)`.
    p: Vec<f64>,
}

impl Marks {
    fn new(n: usize) -> Self {
        Marks {
            m: vec![0.0; n],
            g: vec![0.0; n],
            p: vec![1.0; n],
        }
    }
    fn set_all(&mut self, m: f64, g: f64, p: f64) {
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
    scratch: Vec<f64>,
    /// Whether the AVX2 row kernel may be used.
    avx2: bool,
}

fn detect_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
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
            scratch: vec![0.0; nb * LANE],
            avx2: detect_avx2(),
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
                marks.m[idx] = m as f64;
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

    fn now(&self) -> Now {
        let k = self.win.k as usize;
        Now {
            m: k as f64,
            g: self.win.g[k],
            pw: self.win.pw[k],
            pinv: self.win.pinv[k],
        }
    }

    /// Brings every synapse up to the present.
    #[inline(always)]
    fn full_sync(&mut self) {
        let now = self.now();
        let stride = self.nb * 2 * LANE;
        let n = self.nb * LANE;
        for i in 0..self.n_pre {
            let row = &mut self.syn[i * stride..(i + 1) * stride];
            let mark = (self.rows.m[i], self.rows.g[i], self.rows.p[i]);
            match &self.present {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `avx2` is set only when the CPU has AVX2.
                None if self.avx2 => unsafe {
                    touch_row_avx2::<false, false>(
                        row,
                        mark,
                        &self.cols,
                        &now,
                        &self.rule,
                        &self.zeros,
                        &mut self.scratch,
                    )
                },
                None => touch_row::<false, false, false>(
                    row,
                    &self.zeros,
                    mark,
                    &self.cols,
                    &now,
                    &self.rule,
                    &self.zeros,
                    &mut self.scratch,
                ),
                Some(p) => touch_row::<false, false, true>(
                    row,
                    &p[i * n..(i + 1) * n],
                    mark,
                    &self.cols,
                    &now,
                    &self.rule,
                    &self.zeros,
                    &mut self.scratch,
                ),
            }
        }
        self.rows.set_all(now.m, now.g, now.pinv);
        self.cols.set_all(now.m, now.g, now.pinv);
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
        let (w2, e2) = advance(w, e, m, gm, pm, &self.now(), &self.rule);
        (if present { w2 } else { w }, e2)
    }

    /// Column touch (a post spike): brings column `j` to the present and
    /// adds `a_plus × x_pre_i`.
    #[inline(always)]
    fn touch_col<const MASKED: bool>(&mut self, j: usize, x_pre: &[f64]) {
        let now = self.now();
        let mark = (self.cols.m[j], self.cols.g[j], self.cols.p[j]);
        let rule = self.rule;
        let off = (j / LANE) * 2 * LANE + j % LANE;
        let stride = self.nb * 2 * LANE;
        let pstride = self.nb * LANE;
        let pres: &[f64] = match &self.present {
            Some(p) if MASKED => p,
            _ => &self.zeros,
        };
        let n_pre = self.n_pre;
        let rows = self
            .syn
            .chunks_exact_mut(stride)
            .zip(&self.rows.m[..n_pre])
            .zip(&self.rows.g[..n_pre])
            .zip(&self.rows.p[..n_pre])
            .zip(&x_pre[..n_pre])
            .enumerate();
        for (i, ((((row, &rm), &rg), &rp), &x)) in rows {
            let cell = &mut row[off..off + LANE + 1];
            let newer = rm > mark.0;
            let m = if newer { rm } else { mark.0 };
            let gm = if newer { rg } else { mark.1 };
            let pm = if newer { rp } else { mark.2 };
            let (w, e) = advance(cell[0], cell[LANE], m, gm, pm, &now, &rule);
            if MASKED {
                let pr = pres[i * pstride + j];
                if pr != 0.0 {
                    cell[0] = w;
                }
                cell[LANE] = e + rule.a_plus * x * pr;
            } else {
                cell[0] = w;
                cell[LANE] = e + rule.a_plus * x;
            }
        }
        self.cols.m[j] = now.m;
        self.cols.g[j] = now.g;
        self.cols.p[j] = now.pinv;
    }

    #[inline(always)]
    fn pass(&mut self, pre: &[u32], post: &[u32], x_pre: &[f64], x_post: &[f64], syn: &mut [f64]) {
        let plastic = self.rule.plastic;
        let masked = self.present.is_some();
        if plastic {
            for &j in post {
                if masked {
                    self.touch_col::<true>(j as usize, x_pre);
                } else {
                    self.touch_col::<false>(j as usize, x_pre);
                }
            }
        }
        let now = self.now();
        let stride = self.nb * 2 * LANE;
        let n = self.nb * LANE;
        for &i in pre {
            let i = i as usize;
            let row = &mut self.syn[i * stride..(i + 1) * stride];
            let mark = (self.rows.m[i], self.rows.g[i], self.rows.p[i]);
            macro_rules! go {
                ($ltd:literal, $mask:literal, $p:expr) => {
                    touch_row::<$ltd, true, $mask>(
                        row, $p, mark, &self.cols, &now, &self.rule, x_post, syn,
                    )
                };
            }
            match (&self.present, plastic) {
                #[cfg(target_arch = "x86_64")]
                (None, true) if self.avx2 => {
                    // SAFETY: `avx2` is set only when the CPU has AVX2.
                    unsafe {
                        touch_row_avx2::<true, true>(
                            row, mark, &self.cols, &now, &self.rule, x_post, syn,
                        )
                    }
                }
                #[cfg(target_arch = "x86_64")]
                (None, false) if self.avx2 => {
                    // SAFETY: `avx2` is set only when the CPU has AVX2.
                    unsafe {
                        touch_row_avx2::<false, true>(
                            row, mark, &self.cols, &now, &self.rule, x_post, syn,
                        )
                    }
                }
                (None, true) => go!(true, false, &self.zeros),
                (None, false) => go!(false, false, &self.zeros),
                (Some(p), true) => go!(true, true, &p[i * n..(i + 1) * n]),
                (Some(p), false) => go!(false, true, &p[i * n..(i + 1) * n]),
            }
            self.rows.m[i] = now.m;
            self.rows.g[i] = now.g;
            self.rows.p[i] = now.pinv;
        }
    }
}

/// The present: update index and its table values.
#[derive(Debug, Clone, Copy)]
struct Now {
    m: f64,
    g: f64,
    pw: f64,
    pinv: f64,
}

#[inline(always)]
fn slot(nb: usize, i: usize, j: usize) -> usize {
    (i * nb + j / LANE) * 2 * LANE + j % LANE
}

/// One synapse from mark (m, G[m], D^(−m)) to the present.
#[inline(always)]
fn advance(w: f64, e: f64, m: f64, gm: f64, pm: f64, now: &Now, rule: &Rule) -> (f64, f64) {
    let s = (now.g - gm) * pm;
    let w = clip(w + e * s, rule.w_min, rule.w_max);
    let e = if m == now.m {
        e
    } else {
        flush(e * (now.pw * pm))
    };
    (w, e)
}

/// Row touch: brings one row (`row`, its `nb × 8` values) to the present;
/// with `LTD` adds `a_minus × x_post_j`; with `DELIVER` adds `gain × w` to
/// `syn`. `pres` is the row's presence (only read when `MASKED`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn touch_row<const LTD: bool, const DELIVER: bool, const MASKED: bool>(
    row: &mut [f64],
    pres: &[f64],
    (rm, rg, rp): (f64, f64, f64),
    cols: &Marks,
    now: &Now,
    rule: &Rule,
    x_post: &[f64],
    syn: &mut [f64],
) {
    let n = row.len() / 2;
    let (wmin, wmax, am, gain) = (rule.w_min, rule.w_max, rule.a_minus, rule.gain);
    let blocks = row
        .chunks_exact_mut(2 * LANE)
        .zip(cols.m[..n].chunks_exact(LANE))
        .zip(cols.g[..n].chunks_exact(LANE))
        .zip(cols.p[..n].chunks_exact(LANE))
        .zip(x_post[..n].chunks_exact(LANE))
        .zip(pres[..n].chunks_exact(LANE))
        .zip(syn[..n].chunks_exact_mut(LANE));
    for ((((((blk, cm), cg), cp), xp), pr), sy) in blocks {
        for l in 0..LANE {
            let newer = cm[l] > rm;
            let m = if newer { cm[l] } else { rm };
            let gm = if newer { cg[l] } else { rg };
            let pm = if newer { cp[l] } else { rp };
            let s = (now.g - gm) * pm;
            let w0 = blk[l];
            let e0 = blk[LANE + l];
            let mut w = clip(w0 + e0 * s, wmin, wmax);
            if MASKED && pr[l] == 0.0 {
                w = w0;
            }
            let d = e0 * (now.pw * pm);
            let d = if d.abs() < crate::engine::FLUSH_BELOW {
                0.0
            } else {
                d
            };
            let mut e = if m == now.m { e0 } else { d };
            if LTD {
                if MASKED {
                    e += am * xp[l] * pr[l];
                } else {
                    e += am * xp[l];
                }
            }
            blk[l] = w;
            blk[LANE + l] = e;
            if DELIVER {
                sy[l] += gain * w;
            }
        }
    }
}

/// [`touch_row`] for all-to-all projections with AVX2 intrinsics: the same
/// IEEE operations in the same order (bit-identical to the generic code).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn touch_row_avx2<const LTD: bool, const DELIVER: bool>(
    row: &mut [f64],
    (rm, rg, rp): (f64, f64, f64),
    cols: &Marks,
    now: &Now,
    rule: &Rule,
    x_post: &[f64],
    syn: &mut [f64],
) {
    use std::arch::x86_64::*;
    let n = row.len() / 2;
    assert!(cols.m.len() >= n && cols.g.len() >= n && cols.p.len() >= n && x_post.len() >= n);
    assert!(!DELIVER || syn.len() >= n);
    let rm = _mm256_set1_pd(rm);
    let rg = _mm256_set1_pd(rg);
    let rp = _mm256_set1_pd(rp);
    let now_m = _mm256_set1_pd(now.m);
    let gn = _mm256_set1_pd(now.g);
    let pwn = _mm256_set1_pd(now.pw);
    let wmin = _mm256_set1_pd(rule.w_min);
    let wmax = _mm256_set1_pd(rule.w_max);
    let am = _mm256_set1_pd(rule.a_minus);
    let gain = _mm256_set1_pd(rule.gain);
    let flush_v = _mm256_set1_pd(crate::engine::FLUSH_BELOW);
    let sign = _mm256_set1_pd(-0.0);
    let zero = _mm256_setzero_pd();
    let rp_ = row.as_mut_ptr();
    for b in 0..n / LANE {
        // SAFETY: b·8 + 8 ≤ row.len() = 2n and b·4 + 4 ≤ n ≤ the length of
        // every column array, x_post and syn (asserted above).
        unsafe {
            let wp = rp_.add(b * 2 * LANE);
            let ep = wp.add(LANE);
            let w0 = _mm256_loadu_pd(wp);
            let e0 = _mm256_loadu_pd(ep);
            let cm = _mm256_loadu_pd(cols.m.as_ptr().add(b * LANE));
            let cg = _mm256_loadu_pd(cols.g.as_ptr().add(b * LANE));
            let cp = _mm256_loadu_pd(cols.p.as_ptr().add(b * LANE));
            let newer = _mm256_cmp_pd::<_CMP_GT_OQ>(cm, rm);
            let m = _mm256_blendv_pd(rm, cm, newer);
            let gm = _mm256_blendv_pd(rg, cg, newer);
            let pm = _mm256_blendv_pd(rp, cp, newer);
            let s = _mm256_mul_pd(_mm256_sub_pd(gn, gm), pm);
            let mut w = _mm256_add_pd(w0, _mm256_mul_pd(e0, s));
            w = _mm256_blendv_pd(w, wmin, _mm256_cmp_pd::<_CMP_LT_OQ>(w, wmin));
            w = _mm256_blendv_pd(w, wmax, _mm256_cmp_pd::<_CMP_GT_OQ>(w, wmax));
            let mut d = _mm256_mul_pd(e0, _mm256_mul_pd(pwn, pm));
            let tiny = _mm256_cmp_pd::<_CMP_LT_OQ>(_mm256_andnot_pd(sign, d), flush_v);
            d = _mm256_blendv_pd(d, zero, tiny);
            let mut e = _mm256_blendv_pd(d, e0, _mm256_cmp_pd::<_CMP_EQ_OQ>(m, now_m));
            if LTD {
                let xp = _mm256_loadu_pd(x_post.as_ptr().add(b * LANE));
                e = _mm256_add_pd(e, _mm256_mul_pd(am, xp));
            }
            _mm256_storeu_pd(wp, w);
            _mm256_storeu_pd(ep, e);
            if DELIVER {
                let sp = syn.as_mut_ptr().add(b * LANE);
                _mm256_storeu_pd(
                    sp,
                    _mm256_add_pd(_mm256_loadu_pd(sp), _mm256_mul_pd(gain, w)),
                );
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn pass_avx2(
    e: &mut LazyEngine,
    pre: &[u32],
    post: &[u32],
    x_pre: &[f64],
    x_post: &[f64],
    syn: &mut [f64],
) {
    e.pass(pre, post, x_pre, x_post, syn)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn full_sync_avx2(e: &mut LazyEngine) {
    e.full_sync()
}

impl LazyEngine {
    fn sync_all(&mut self) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports the features the function enables.
                unsafe { full_sync_avx2(self) };
                return;
            }
        }
        self.full_sync();
    }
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
        if pre.is_empty() && (post.is_empty() || !self.rule.plastic) {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports the features the function enables.
                unsafe { pass_avx2(self, pre, post, x_pre, x_post, syn) };
                return;
            }
        }
        self.pass(pre, post, x_pre, x_post, syn);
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
            self.sync_all();
        }
        if sign != 0 {
            self.win.sign = sign;
        }
        let k = self.win.k as usize;
        self.win.g[k + 1] = self.win.g[k] + inc * self.win.pw[k];
        self.win.k += 1;
        if self.win.k == self.win.len {
            self.sync_all();
            self.win.base += self.win.len as u64;
            self.win.k = 0;
            self.win.g[0] = 0.0;
            self.rows.set_all(0.0, 0.0, 1.0);
            self.cols.set_all(0.0, 0.0, 1.0);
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
        for &m in self.rows.m.iter().chain(&self.cols.m) {
            w.u32(m as u32);
        }
        w.f64s(&self.syn);
    }
}
