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
//! stored in lines of 8 postsynaptic neurons, `[w × 8, e × 8]` (128 bytes),
//! line (b, i) holding pre i and posts 8b..8b+8, in block-column-major
//! order (all pre neurons of block 0, then block 1, ...): a column touch
//! reads consecutive lines (with AVX-512 gathers and scatters, 8 rows at a
//! time), a row touch one line per block at a fixed stride (prefetched, one
//! AVX-512 or two AVX2 operations per line). The kernels exist in portable,
//! AVX2 and AVX-512 forms, chosen at run time, doing the same IEEE
//! operations in the same order (a test checks them bit for bit).
//!
//! The result equals the dense reference up to rounding (the products and
//! sums are formed in another order): weights agree to ~1e-14 relative.
//! Identical spike trains follow as long as the network does not amplify
//! such differences (a chaotic regime does; see `tests/engines.rs`).

use crate::StateError;
use crate::engine::{Rule, SynapseEngine, clip, flush};
use crate::state::{Reader, Writer};

/// Postsynaptic neurons per line.
pub(crate) const LANE: usize = 8;
/// f64 per line: `w × LANE` then `e × LANE` (128 bytes, two cache lines).
const LINE: usize = 2 * LANE;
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
    /// Line (b, i) at `(b × n_pre + i) × 8`: `w[4]` then `e[4]`.
    syn: Vec<f64>,
    /// 1.0 where a synapse exists, 0.0 elsewhere, at `(b × n_pre + i) × 4 +
    /// j % 4`; `None` when all-to-all.
    present: Option<Vec<f64>>,
    rows: Marks,
    cols: Marks,
    win: Window,
    /// Whether the AVX2 kernels may be used.
    avx2: bool,
    /// Whether the AVX-512 column kernel may be used.
    avx512: bool,
}

fn detect_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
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
        let mut syn = vec![0.0; n_pre * nb * LINE];
        let present = exists.map(|m| {
            let mut p = vec![0.0; n_pre * nb * LANE];
            for i in 0..n_pre {
                for j in 0..n_post {
                    if m[i * n_post + j] {
                        p[pslot(n_pre, i, j)] = 1.0;
                    }
                }
            }
            p
        });
        for i in 0..n_pre {
            for j in 0..n_post {
                if exists.is_none_or(|m| m[i * n_post + j]) {
                    syn[slot(n_pre, i, j)] = w_init;
                }
            }
        }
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
            avx2: detect_avx2(),
            avx512: detect_avx512(),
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
        let syn = r.f64s("lazy synapses", n_pre * nb * LINE)?;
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
                let s = slot(n_pre, i, j);
                if e.syn[s] != 0.0 || e.syn[s + LANE] != 0.0 {
                    return Err(StateError::Malformed("lazy padding is not zero".into()));
                }
            }
        }
        Ok(e)
    }

    /// Uses only the portable code paths (tests compare them with the
    /// SIMD ones bit for bit).
    #[cfg(test)]
    pub(crate) fn force_portable(&mut self) {
        self.avx2 = false;
        self.avx512 = false;
    }

    /// Uses AVX2 at most (tests run the AVX2 kernels on AVX-512 machines).
    #[cfg(test)]
    pub(crate) fn force_avx2_at_most(&mut self) {
        self.avx512 = false;
    }

    #[inline(always)]
    fn now(&self) -> Now {
        let k = self.win.k as usize;
        Now {
            m: k as f64,
            g: self.win.g[k],
            pw: self.win.pw[k],
            pinv: self.win.pinv[k],
        }
    }

    /// Brings every synapse up to the present (a dense pass in memory
    /// order).
    #[inline(always)]
    fn full_sync(&mut self) {
        let now = self.now();
        let n_pre = self.n_pre;
        let rule = self.rule;
        for b in 0..self.nb {
            let c = cols8(&self.cols, b);
            for i in 0..n_pre {
                let off = (b * n_pre + i) * LINE;
                let rm = (self.rows.m[i], self.rows.g[i], self.rows.p[i]);
                let mut sink = [0.0; LANE];
                match &self.present {
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `avx512` is set only when the CPU has AVX-512F.
                    None if self.avx512 => unsafe {
                        line_avx512::<false, false>(
                            &mut self.syn,
                            off,
                            rm,
                            &c,
                            &now,
                            &rule,
                            &ZERO8,
                            &mut sink,
                        )
                    },
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `avx2` is set only when the CPU has AVX2.
                    None if self.avx2 => unsafe {
                        line_avx2::<false, false>(
                            &mut self.syn,
                            off,
                            rm,
                            &c,
                            &now,
                            &rule,
                            &ZERO8,
                            &mut sink,
                        )
                    },
                    None => line_generic::<false, false, false>(
                        &mut self.syn,
                        off,
                        &ONE8,
                        rm,
                        &c,
                        &now,
                        &rule,
                        &ZERO8,
                        &mut sink,
                    ),
                    Some(p) => {
                        let k = (b * n_pre + i) * LANE;
                        let pr: &[f64; LANE] = p[k..k + LANE].try_into().expect("8");
                        line_generic::<false, false, true>(
                            &mut self.syn,
                            off,
                            pr,
                            rm,
                            &c,
                            &now,
                            &rule,
                            &ZERO8,
                            &mut sink,
                        )
                    }
                }
            }
        }
        self.rows.set_all(now.m, now.g, now.pinv);
        self.cols.set_all(now.m, now.g, now.pinv);
        self.win.sign = 0;
    }

    /// Weights (`w`) or eligibilities brought to the present, row-major.
    fn synced_copy(&self, w: bool) -> Vec<f64> {
        let mut out = vec![0.0; self.n_pre * self.n_post];
        #[cfg(target_arch = "x86_64")]
        if self.avx512 {
            // SAFETY: `avx512` is set only when the CPU has AVX-512F.
            unsafe { synced_copy_avx512(self, w, &mut out) };
            return out;
        }
        self.synced_all(|k, wv, ev| out[k] = if w { wv } else { ev });
        out
    }

    /// Every synapse brought to the present, without storing it:
    /// `f(i × n_post + j, w, e)`, in memory order, with the same kernels as a
    /// full synchronisation (so the same values).
    #[inline(always)]
    fn synced_all(&self, mut f: impl FnMut(usize, f64, f64)) {
        let now = self.now();
        let (n_pre, n_post) = (self.n_pre, self.n_post);
        for b in 0..self.nb {
            let c = cols8(&self.cols, b);
            for i in 0..n_pre {
                let off = (b * n_pre + i) * LINE;
                let mut line: [f64; LINE] = self.syn[off..off + LINE].try_into().expect("16");
                let rm = (self.rows.m[i], self.rows.g[i], self.rows.p[i]);
                let mut sink = [0.0; LANE];
                match &self.present {
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `avx512` is set only when the CPU has AVX-512F.
                    None if self.avx512 => unsafe {
                        line_avx512::<false, false>(
                            &mut line, 0, rm, &c, &now, &self.rule, &ZERO8, &mut sink,
                        )
                    },
                    None => line_generic::<false, false, false>(
                        &mut line, 0, &ONE8, rm, &c, &now, &self.rule, &ZERO8, &mut sink,
                    ),
                    Some(p) => {
                        let k = (b * n_pre + i) * LANE;
                        let pr: &[f64; LANE] = p[k..k + LANE].try_into().expect("8");
                        line_generic::<false, false, true>(
                            &mut line, 0, pr, rm, &c, &now, &self.rule, &ZERO8, &mut sink,
                        )
                    }
                }
                for l in 0..LANE.min(n_post.saturating_sub(b * LANE)) {
                    f(i * n_post + b * LANE + l, line[l], line[LANE + l]);
                }
            }
        }
    }

    /// Column touch (a post spike): brings column `j` to the present and
    /// adds `a_plus × x_pre_i`.
    #[inline(always)]
    fn touch_col(&mut self, j: usize, x_pre: &[f64]) {
        let now = self.now();
        let mark = (self.cols.m[j], self.cols.g[j], self.cols.p[j]);
        let n_pre = self.n_pre;
        let b = j / LANE;
        let l = j % LANE;
        let block = &mut self.syn[b * n_pre * LINE..(b + 1) * n_pre * LINE];
        match &self.present {
            None => {
                #[cfg(target_arch = "x86_64")]
                if self.avx512 {
                    // SAFETY: `avx512` is set only when the CPU has AVX-512F.
                    unsafe { col_avx512(block, l, mark, &self.rows, &now, &self.rule, x_pre) };
                } else {
                    col_generic::<false>(block, &[], l, mark, &self.rows, &now, &self.rule, x_pre);
                }
                #[cfg(not(target_arch = "x86_64"))]
                col_generic::<false>(block, &[], l, mark, &self.rows, &now, &self.rule, x_pre);
            }
            Some(p) => {
                let pb = &p[b * n_pre * LANE..(b + 1) * n_pre * LANE];
                col_generic::<true>(block, pb, l, mark, &self.rows, &now, &self.rule, x_pre);
            }
        }
        self.cols.m[j] = now.m;
        self.cols.g[j] = now.g;
        self.cols.p[j] = now.pinv;
    }

    /// Row touch (a pre spike): brings row `i` to the present, adds LTD
    /// (plastic projections) and delivers `gain × w` into `syn`.
    #[inline(always)]
    fn touch_row(&mut self, i: usize, x_post: &[f64], syn: &mut [f64]) {
        let now = self.now();
        let rm = (self.rows.m[i], self.rows.g[i], self.rows.p[i]);
        let n_pre = self.n_pre;
        let plastic = self.rule.plastic;
        let rule = self.rule;
        let x_post = &x_post[..self.nb * LANE];
        let syn = &mut syn[..self.nb * LANE];
        // Fetch the row's lines (one per block, a fixed stride apart).
        #[cfg(target_arch = "x86_64")]
        for b in 0..self.nb {
            let p = self.syn.as_ptr().wrapping_add((b * n_pre + i) * LINE);
            // SAFETY: a prefetch never faults and reads nothing.
            unsafe {
                std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                    p as *const i8,
                )
            };
        }
        for b in 0..self.nb {
            let off = (b * n_pre + i) * LINE;
            let c = cols8(&self.cols, b);
            let xp: &[f64; LANE] = x_post[b * LANE..b * LANE + LANE].try_into().expect("8");
            let sy: &mut [f64; LANE] = (&mut syn[b * LANE..b * LANE + LANE]).try_into().expect("8");
            match (&self.present, plastic) {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `avx512` is set only when the CPU has AVX-512F.
                (None, true) if self.avx512 => unsafe {
                    line_avx512::<true, true>(&mut self.syn, off, rm, &c, &now, &rule, xp, sy)
                },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `avx512` is set only when the CPU has AVX-512F.
                (None, false) if self.avx512 => unsafe {
                    line_avx512::<false, true>(&mut self.syn, off, rm, &c, &now, &rule, xp, sy)
                },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `avx2` is set only when the CPU has AVX2.
                (None, true) if self.avx2 => unsafe {
                    line_avx2::<true, true>(&mut self.syn, off, rm, &c, &now, &rule, xp, sy)
                },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `avx2` is set only when the CPU has AVX2.
                (None, false) if self.avx2 => unsafe {
                    line_avx2::<false, true>(&mut self.syn, off, rm, &c, &now, &rule, xp, sy)
                },
                (None, true) => line_generic::<true, true, false>(
                    &mut self.syn,
                    off,
                    &ONE8,
                    rm,
                    &c,
                    &now,
                    &rule,
                    xp,
                    sy,
                ),
                (None, false) => line_generic::<false, true, false>(
                    &mut self.syn,
                    off,
                    &ONE8,
                    rm,
                    &c,
                    &now,
                    &rule,
                    xp,
                    sy,
                ),
                (Some(p), _) => {
                    let k = (b * n_pre + i) * LANE;
                    let pr: &[f64; LANE] = p[k..k + LANE].try_into().expect("8");
                    if plastic {
                        line_generic::<true, true, true>(
                            &mut self.syn,
                            off,
                            pr,
                            rm,
                            &c,
                            &now,
                            &rule,
                            xp,
                            sy,
                        )
                    } else {
                        line_generic::<false, true, true>(
                            &mut self.syn,
                            off,
                            pr,
                            rm,
                            &c,
                            &now,
                            &rule,
                            xp,
                            sy,
                        )
                    }
                }
            }
        }
        self.rows.m[i] = now.m;
        self.rows.g[i] = now.g;
        self.rows.p[i] = now.pinv;
    }

    #[inline(always)]
    fn pass(&mut self, pre: &[u32], post: &[u32], x_pre: &[f64], x_post: &[f64], syn: &mut [f64]) {
        if self.rule.plastic {
            for &j in post {
                self.touch_col(j as usize, x_pre);
            }
        }
        for &i in pre {
            self.touch_row(i as usize, x_post, syn);
        }
    }
}

const ZERO8: [f64; LANE] = [0.0; LANE];
const ONE8: [f64; LANE] = [1.0; LANE];

/// Column marks of block b.
#[derive(Debug, Clone, Copy)]
struct Cols8 {
    m: [f64; LANE],
    g: [f64; LANE],
    p: [f64; LANE],
}

#[inline(always)]
fn cols8(cols: &Marks, b: usize) -> Cols8 {
    let r = b * LANE..b * LANE + LANE;
    Cols8 {
        m: cols.m[r.clone()].try_into().expect("8"),
        g: cols.g[r.clone()].try_into().expect("8"),
        p: cols.p[r].try_into().expect("8"),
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

/// Index of w(i, j) in `syn` (e is `LANE` further).
#[inline(always)]
fn slot(n_pre: usize, i: usize, j: usize) -> usize {
    ((j / LANE) * n_pre + i) * LINE + j % LANE
}

/// Index of presence(i, j).
#[inline(always)]
fn pslot(n_pre: usize, i: usize, j: usize) -> usize {
    ((j / LANE) * n_pre + i) * LANE + j % LANE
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

/// One line (8 synapses of one row, at `syn[off..off + 16]`) to the
/// present; with `LTD` adds `a_minus × x_post`; with `DELIVER` adds
/// `gain × w` to `sy`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn line_generic<const LTD: bool, const DELIVER: bool, const MASKED: bool>(
    syn: &mut [f64],
    off: usize,
    pr: &[f64; LANE],
    (rm, rg, rp): (f64, f64, f64),
    c: &Cols8,
    now: &Now,
    rule: &Rule,
    xp: &[f64; LANE],
    sy: &mut [f64; LANE],
) {
    let line: &mut [f64; LINE] = (&mut syn[off..off + LINE]).try_into().expect("line of 16");
    for l in 0..LANE {
        let newer = c.m[l] > rm;
        let m = if newer { c.m[l] } else { rm };
        let gm = if newer { c.g[l] } else { rg };
        let pm = if newer { c.p[l] } else { rp };
        let s = (now.g - gm) * pm;
        let w0 = line[l];
        let e0 = line[LANE + l];
        let mut w = clip(w0 + e0 * s, rule.w_min, rule.w_max);
        if MASKED && pr[l] == 0.0 {
            w = w0;
        }
        let d = flush(e0 * (now.pw * pm));
        let mut e = if m == now.m { e0 } else { d };
        if LTD {
            if MASKED {
                e += rule.a_minus * xp[l] * pr[l];
            } else {
                e += rule.a_minus * xp[l];
            }
        }
        line[l] = w;
        line[LANE + l] = e;
        if DELIVER {
            sy[l] += rule.gain * w;
        }
    }
}

/// [`line_generic`] (all-to-all) with AVX2 intrinsics, two halves of 4:
/// the same IEEE operations in the same order, so bit-identical.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
#[inline]
fn line_avx2<const LTD: bool, const DELIVER: bool>(
    syn: &mut [f64],
    off: usize,
    (rm, rg, rp): (f64, f64, f64),
    c: &Cols8,
    now: &Now,
    rule: &Rule,
    xp: &[f64; LANE],
    sy: &mut [f64; LANE],
) {
    use std::arch::x86_64::*;
    let line: &mut [f64; LINE] = (&mut syn[off..off + LINE]).try_into().expect("line of 16");
    // SAFETY: every pointer is into a fixed-size array of 8 or 16 f64.
    unsafe {
        for h in 0..2 {
            let wp = line.as_mut_ptr().add(4 * h);
            let ep = wp.add(LANE);
            let (w, e) = kernel_avx2::<LTD>(
                _mm256_loadu_pd(wp),
                _mm256_loadu_pd(ep),
                (_mm256_set1_pd(rm), _mm256_set1_pd(rg), _mm256_set1_pd(rp)),
                (
                    _mm256_loadu_pd(c.m.as_ptr().add(4 * h)),
                    _mm256_loadu_pd(c.g.as_ptr().add(4 * h)),
                    _mm256_loadu_pd(c.p.as_ptr().add(4 * h)),
                ),
                now,
                rule,
                _mm256_loadu_pd(xp.as_ptr().add(4 * h)),
            );
            _mm256_storeu_pd(wp, w);
            _mm256_storeu_pd(ep, e);
            if DELIVER {
                let sp = sy.as_mut_ptr().add(4 * h);
                let g = _mm256_set1_pd(rule.gain);
                _mm256_storeu_pd(sp, _mm256_add_pd(_mm256_loadu_pd(sp), _mm256_mul_pd(g, w)));
            }
        }
    }
}

/// The AVX2 arithmetic of 4 synapses: returns (w, e).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
#[allow(clippy::type_complexity)]
fn kernel_avx2<const LTD: bool>(
    w0: std::arch::x86_64::__m256d,
    e0: std::arch::x86_64::__m256d,
    (rm, rg, rp): (
        std::arch::x86_64::__m256d,
        std::arch::x86_64::__m256d,
        std::arch::x86_64::__m256d,
    ),
    (cm, cg, cp): (
        std::arch::x86_64::__m256d,
        std::arch::x86_64::__m256d,
        std::arch::x86_64::__m256d,
    ),
    now: &Now,
    rule: &Rule,
    xp: std::arch::x86_64::__m256d,
) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    let newer = _mm256_cmp_pd::<_CMP_GT_OQ>(cm, rm);
    let m = _mm256_blendv_pd(rm, cm, newer);
    let gm = _mm256_blendv_pd(rg, cg, newer);
    let pm = _mm256_blendv_pd(rp, cp, newer);
    let s = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(now.g), gm), pm);
    let mut w = _mm256_add_pd(w0, _mm256_mul_pd(e0, s));
    let wmin = _mm256_set1_pd(rule.w_min);
    let wmax = _mm256_set1_pd(rule.w_max);
    w = _mm256_blendv_pd(w, wmin, _mm256_cmp_pd::<_CMP_LT_OQ>(w, wmin));
    w = _mm256_blendv_pd(w, wmax, _mm256_cmp_pd::<_CMP_GT_OQ>(w, wmax));
    let mut d = _mm256_mul_pd(e0, _mm256_mul_pd(_mm256_set1_pd(now.pw), pm));
    let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), d);
    let tiny = _mm256_cmp_pd::<_CMP_LT_OQ>(abs, _mm256_set1_pd(crate::engine::FLUSH_BELOW));
    d = _mm256_blendv_pd(d, _mm256_setzero_pd(), tiny);
    let mut e = _mm256_blendv_pd(d, e0, _mm256_cmp_pd::<_CMP_EQ_OQ>(m, _mm256_set1_pd(now.m)));
    if LTD {
        e = _mm256_add_pd(e, _mm256_mul_pd(_mm256_set1_pd(rule.a_minus), xp));
    }
    (w, e)
}

/// [`line_generic`] (all-to-all) with AVX-512 intrinsics, 8 at once: the
/// same IEEE operations in the same order, so bit-identical.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[allow(clippy::too_many_arguments)]
#[inline]
fn line_avx512<const LTD: bool, const DELIVER: bool>(
    syn: &mut [f64],
    off: usize,
    (rm, rg, rp): (f64, f64, f64),
    c: &Cols8,
    now: &Now,
    rule: &Rule,
    xp: &[f64; LANE],
    sy: &mut [f64; LANE],
) {
    use std::arch::x86_64::*;
    let line: &mut [f64; LINE] = (&mut syn[off..off + LINE]).try_into().expect("line of 16");
    // SAFETY: every pointer is into a fixed-size array of 8 or 16 f64.
    unsafe {
        let wp = line.as_mut_ptr();
        let ep = wp.add(LANE);
        let w0 = _mm512_loadu_pd(wp);
        let e0 = _mm512_loadu_pd(ep);
        let (rm, rg, rp) = (_mm512_set1_pd(rm), _mm512_set1_pd(rg), _mm512_set1_pd(rp));
        let cm = _mm512_loadu_pd(c.m.as_ptr());
        let newer = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(cm, rm);
        let m = _mm512_mask_blend_pd(newer, rm, cm);
        let gm = _mm512_mask_blend_pd(newer, rg, _mm512_loadu_pd(c.g.as_ptr()));
        let pm = _mm512_mask_blend_pd(newer, rp, _mm512_loadu_pd(c.p.as_ptr()));
        let s = _mm512_mul_pd(_mm512_sub_pd(_mm512_set1_pd(now.g), gm), pm);
        let mut w = _mm512_add_pd(w0, _mm512_mul_pd(e0, s));
        let wmin = _mm512_set1_pd(rule.w_min);
        let wmax = _mm512_set1_pd(rule.w_max);
        w = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(w, wmin), w, wmin);
        w = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(w, wmax), w, wmax);
        let d = _mm512_mul_pd(e0, _mm512_mul_pd(_mm512_set1_pd(now.pw), pm));
        let tiny = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(
            _mm512_abs_pd(d),
            _mm512_set1_pd(crate::engine::FLUSH_BELOW),
        );
        let d = _mm512_mask_blend_pd(tiny, d, _mm512_setzero_pd());
        let mut e = _mm512_mask_blend_pd(
            _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(m, _mm512_set1_pd(now.m)),
            d,
            e0,
        );
        if LTD {
            e = _mm512_add_pd(
                e,
                _mm512_mul_pd(_mm512_set1_pd(rule.a_minus), _mm512_loadu_pd(xp.as_ptr())),
            );
        }
        _mm512_storeu_pd(wp, w);
        _mm512_storeu_pd(ep, e);
        if DELIVER {
            let sp = sy.as_mut_ptr();
            let g = _mm512_set1_pd(rule.gain);
            _mm512_storeu_pd(sp, _mm512_add_pd(_mm512_loadu_pd(sp), _mm512_mul_pd(g, w)));
        }
    }
}

/// A column (lane `l` of every line of a block) to the present, plus LTP.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn col_generic<const MASKED: bool>(
    block: &mut [f64],
    pres: &[f64],
    l: usize,
    (cm, cg, cp): (f64, f64, f64),
    rows: &Marks,
    now: &Now,
    rule: &Rule,
    x_pre: &[f64],
) {
    let n_pre = block.len() / LINE;
    let (rm, rg, rp, xp) = (
        &rows.m[..n_pre],
        &rows.g[..n_pre],
        &rows.p[..n_pre],
        &x_pre[..n_pre],
    );
    for i in 0..n_pre {
        let s = i * LINE + l;
        let newer = rm[i] > cm;
        let m = if newer { rm[i] } else { cm };
        let gm = if newer { rg[i] } else { cg };
        let pm = if newer { rp[i] } else { cp };
        let (w, e) = advance(block[s], block[s + LANE], m, gm, pm, now, rule);
        if MASKED {
            let pr = pres[i * LANE + l];
            if pr != 0.0 {
                block[s] = w;
            }
            block[s + LANE] = e + rule.a_plus * xp[i] * pr;
        } else {
            block[s] = w;
            block[s + LANE] = e + rule.a_plus * xp[i];
        }
    }
}

/// [`col_generic`] (all-to-all) with AVX-512 gathers and scatters, 8 lines
/// at a time: the same IEEE operations, so bit-identical.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[allow(clippy::too_many_arguments)]
fn col_avx512(
    block: &mut [f64],
    l: usize,
    (cm, cg, cp): (f64, f64, f64),
    rows: &Marks,
    now: &Now,
    rule: &Rule,
    x_pre: &[f64],
) {
    use std::arch::x86_64::*;
    let n_pre = block.len() / LINE;
    assert!(rows.m.len() >= n_pre && rows.g.len() >= n_pre && rows.p.len() >= n_pre);
    assert!(x_pre.len() >= n_pre && l < LANE);
    let full = n_pre / 8 * 8;
    let step = LINE as i64;
    let idx = _mm512_setr_epi64(
        0,
        step,
        2 * step,
        3 * step,
        4 * step,
        5 * step,
        6 * step,
        7 * step,
    );
    let cmv = _mm512_set1_pd(cm);
    let cgv = _mm512_set1_pd(cg);
    let cpv = _mm512_set1_pd(cp);
    let gn = _mm512_set1_pd(now.g);
    let pwn = _mm512_set1_pd(now.pw);
    let nm = _mm512_set1_pd(now.m);
    let wmin = _mm512_set1_pd(rule.w_min);
    let wmax = _mm512_set1_pd(rule.w_max);
    let ap = _mm512_set1_pd(rule.a_plus);
    let fl = _mm512_set1_pd(crate::engine::FLUSH_BELOW);
    let wbase = block.as_mut_ptr().wrapping_add(l);
    // SAFETY: for i < full, lines i..i+8 are inside `block` (LINE f64 each),
    // so the gathered/scattered addresses wp + LINE·k and wp + LINE·k + LANE
    // (k < 8) are in bounds; rows and x_pre hold n_pre values (asserted).
    unsafe {
        let mut i = 0;
        while i < full {
            let wp = wbase.add(i * LINE);
            let ep = wp.add(LANE);
            let w0 = _mm512_i64gather_pd::<8>(idx, wp as *const f64);
            let e0 = _mm512_i64gather_pd::<8>(idx, ep as *const f64);
            let rm = _mm512_loadu_pd(rows.m.as_ptr().add(i));
            let rg = _mm512_loadu_pd(rows.g.as_ptr().add(i));
            let rp = _mm512_loadu_pd(rows.p.as_ptr().add(i));
            let newer = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(rm, cmv);
            let m = _mm512_mask_blend_pd(newer, cmv, rm);
            let gm = _mm512_mask_blend_pd(newer, cgv, rg);
            let pm = _mm512_mask_blend_pd(newer, cpv, rp);
            let s = _mm512_mul_pd(_mm512_sub_pd(gn, gm), pm);
            let mut w = _mm512_add_pd(w0, _mm512_mul_pd(e0, s));
            w = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(w, wmin), w, wmin);
            w = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(w, wmax), w, wmax);
            let d = _mm512_mul_pd(e0, _mm512_mul_pd(pwn, pm));
            let tiny = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(_mm512_abs_pd(d), fl);
            let d = _mm512_mask_blend_pd(tiny, d, _mm512_setzero_pd());
            let e = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_EQ_OQ>(m, nm), d, e0);
            let e = _mm512_add_pd(e, _mm512_mul_pd(ap, _mm512_loadu_pd(x_pre.as_ptr().add(i))));
            _mm512_i64scatter_pd::<8>(wp, idx, w);
            _mm512_i64scatter_pd::<8>(ep, idx, e);
            i += 8;
        }
    }
    // The remaining lines.
    let tail = &mut block[full * LINE..];
    for t in 0..n_pre - full {
        let i = full + t;
        let s = t * LINE + l;
        let newer = rows.m[i] > cm;
        let m = if newer { rows.m[i] } else { cm };
        let gm = if newer { rows.g[i] } else { cg };
        let pm = if newer { rows.p[i] } else { cp };
        let (w, e) = advance(tail[s], tail[s + LANE], m, gm, pm, now, rule);
        tail[s] = w;
        tail[s + LANE] = e + rule.a_plus * x_pre[i];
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
#[target_feature(enable = "avx512f,avx2")]
fn synced_copy_avx512(e: &LazyEngine, w: bool, out: &mut [f64]) {
    e.synced_all(|k, wv, ev| out[k] = if w { wv } else { ev });
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn full_sync_avx2(e: &mut LazyEngine) {
    e.full_sync()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2")]
fn pass_avx512(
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
#[target_feature(enable = "avx512f,avx2")]
fn full_sync_avx512(e: &mut LazyEngine) {
    e.full_sync()
}

impl LazyEngine {
    fn sync_all(&mut self) {
        #[cfg(target_arch = "x86_64")]
        {
            if self.avx512 {
                // SAFETY: `avx512` is set only when the CPU has AVX-512F (and so AVX2).
                unsafe { full_sync_avx512(self) };
                return;
            }
            if self.avx2 {
                // SAFETY: `avx2` is set only when the CPU has AVX2.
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
            if self.avx512 {
                // SAFETY: `avx512` is set only when the CPU has AVX-512F (and so AVX2).
                unsafe { pass_avx512(self, pre, post, x_pre, x_post, syn) };
                return;
            }
            if self.avx2 {
                // SAFETY: `avx2` is set only when the CPU has AVX2.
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
        self.synced_copy(true)
    }

    fn eligibility(&self) -> Vec<f64> {
        self.synced_copy(false)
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
