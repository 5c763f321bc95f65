//! The event-driven (lazy) synapse engine.
//!
//! # Scheme
//! A synapse (i, j) is brought up to date only when its presynaptic neuron
//! i fires (a *row touch*: the row's weights are needed then anyway, to be
//! delivered). A postsynaptic spike costs O(1), whatever the number of
//! presynaptic neurons: the LTP it causes is kept in per-column sums and
//! folded into each synapse at the next touch of its row. Everything is
//! expressed in a *window* of at most W weight updates (and a bounded
//! number of steps), after which every synapse is synchronised and the
//! window restarts.
//!
//! **Eligibility.** Between two spikes of pre neuron i (its row touches at
//! steps t_i and n), the trace i's post partners pair with is exactly
//! `x_i(τ) = X_i × td^(τ − t_i)` (`td` the trace decay, `X_i` the trace
//! just after i's spike: 1, or the old trace + 1 with additive traces),
//! i.e. `r_i × a_τ` with `r_i = X_i × td^(base − t_i)` per row and
//! `a_τ = td^(τ − base)` per step (`base` the window's first step). With
//! `D` the eligibility decay and k the number of updates done in the
//! window, a synapse's eligibility in *window units* `F = e × D^(−k)` only
//! changes by LTP between row touches, so
//!
//! ```text
//! F(k) = E_ij + A+ × r_i × (CA_j(k) − σA_ij),   CA_j = Σ_{post spikes τ of j} a_τ × D^(−k(τ))
//! ```
//!
//! with `E_ij` the synapse's F at its last touch and `σA_ij` the column sum
//! then (stored per synapse). A post spike adds one term to `CA_j` (and to
//! `CB_j = Σ a_τ D^(−k(τ)) G[k(τ)]`), nothing else.
//!
//! **Weight.** `G[k] = Σ_{l<k} inc_l D^l` (`inc_l = rate × DA_l`, 0 when
//! frozen) is the window's prefix sum, so that the update k adds
//! `(G[k+1] − G[k]) × F(k)` to the weight. Summing over the updates m..n
//! between two touches (m the touch's update index) gives the unclipped
//! change in closed form:
//!
//! ```text
//! T = E_ij (G[n] − G[m]) + A+ r_i (G[n] (CA_j − σA_ij) − (CB_j − σB_ij))
//! ```
//!
//! **Clipping, exactly.** Within a window the increments `inc` have one
//! sign (an update of the opposite sign restarts the window first) and `F`
//! is monotone between touches (LTP only, of the sign of `A+`), so the
//! unclipped path is unimodal: it first moves one way while `F` has the
//! sign of `E_ij`, then the other way once LTP has crossed zero. Clipping
//! at every update then equals, with `Q` the part of `T` after the
//! crossing and `inc, A+ ≥ 0` (the other sign combinations mirror it),
//! `w ← min(w_max, max(w_min, w + T − Q) + Q)`. When the crossing happened
//! in the column's last spike period K0 (or there was none), `Q = F ×
//! (G[n] − G[max(K0, m)])`: one multiply per synapse with per-column
//! `G[K0]`. A crossing in an earlier period (two or more post spikes in
//! the interval, the first of which already turned `F` around: about 0.1
//! % of touches in the benchmark protocol) is detected per line of 8
//! synapses and that line is recomputed from the column's level at every
//! update of the interval (kept per window, one row of levels per update):
//! exact, just slower.
//!
//! **LTD and transmission** happen at the touch itself: `E ← F + A− ×
//! x_post_j × D^(−n)`, then `syn_j += gain × w`. Non-plastic projections
//! only deliver.
//!
//! **Windows of zero increments** (learning frozen, or no dopamine): a
//! window holds increments of one sign, and a zero increment after
//! nonzero ones restarts it, so in a window whose sign is still 0 every
//! `G[k]` is exactly 0: `T` and `Q` vanish and the clipping gives `w`
//! back, bit for bit. Its folds then compute only `F` (and a touch skips
//! the `dg0` scratch): the testing phase's synapse work is the eligibility
//! and the delivery. A test runs every randomised protocol with and
//! without this shortcut and compares all the bits.
//!
//! **Windows.** Every W updates (`D^(−W) ≤ 32`, at most 64), after at
//! most `L` steps (`td^(−L) ≤ 32`), when a column sum passes 256, and
//! before an update whose `inc` has the sign opposite to the window's,
//! every synapse is brought to the present (`w`, `E = flush(e)`, `σ = 0`)
//! and the sums restart from zero. Bounding the ranges of `D^(−k)`,
//! `r_i` and `CA` bounds the cancellation errors of the differences above
//! to a few hundred ulp of the terms. The result equals the dense
//! reference up to rounding (weights within ~1e-12; tests check 1e-10
//! over randomised protocols with weights pinned at their bounds).
//!
//! # Layout and kernels
//! Synapses are stored row-major in lines of 8 postsynaptic neurons,
//! `[w × 8, E × 8, σA × 8, σB × 8]` (256 bytes, 32 bytes per synapse), so
//! a row touch streams through contiguous memory; column sums and the
//! per-step vectors are contiguous arrays indexed by the postsynaptic
//! neuron. The kernels are written once, on arrays of 8 lanes, and
//! compiled for AVX-512, AVX2 + FMA and the portable baseline, chosen at
//! run time; they use fused multiply-adds (`f64::mul_add`, a libm call
//! where the hardware has none), so every path performs the same IEEE
//! operations and gives the same bits (tests check it).

use crate::StateError;
use crate::engine::{Rule, SynapseEngine, flush};
#[cfg(target_arch = "x86_64")]
use crate::simd::{A2, A5};
use crate::simd::{AVec, P8, V8};
use crate::state::{Reader, Writer};

/// Postsynaptic neurons per line.
pub(crate) const LANE: usize = 8;
/// f64 per line: `w`, `E`, `σA`, `σB`, `LANE` of each (256 bytes).
const LINE: usize = 4 * LANE;
/// Largest synchronisation window, in weight updates.
const MAX_WINDOW: usize = 64;
/// Largest window, in steps.
const MAX_WINDOW_MS: usize = 4096;
/// Largest factor `D^(−k)` or `td^(−(t − base))` a window may reach.
const RANGE: f64 = 32.0;
/// Spike periods remembered per column (the fast paths resolve a zero
/// crossing in any of them; older ones take the per-update path).
const RECORDS: usize = 4;
/// A column sum above this restarts the window at the next step.
const LEVEL_LIMIT: f64 = 256.0;

/// The `dg0` scratch: `G[k] − G[K0]` per column, from the window's prefix
/// sum now (`g_now`) and each column's `G[K0]`.
fn dg0_values(g_now: f64, rec_g: &[f64], out: &mut [f64]) {
    for (d, &g0) in out.iter_mut().zip(rec_g) {
        *d = g_now - g0;
    }
}

/// Rounds `n` up to a multiple of [`LANE`].
pub(crate) fn padded(n: usize) -> usize {
    n.div_ceil(LANE) * LANE
}

/// Which compiled form of the kernels runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Isa {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

fn detect() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx2") && has!("fma") {
            return Isa::Avx512;
        }
        if has!("avx2") && has!("fma") {
            return Isa::Avx2;
        }
    }
    Isa::Portable
}

/// Powers `x^0, x^1, …` while `x^(−k) ≤ RANGE`, at most `max + 1` of them
/// (repeated products, so the same bits everywhere).
fn powers(x: f64, max: usize) -> Vec<f64> {
    let mut p = vec![1.0];
    while p.len() <= max {
        let next = p[p.len() - 1] * x;
        if 1.0 / next > RANGE {
            break;
        }
        p.push(next);
    }
    p
}

/// The window: its position, prefix sums and tables.
#[derive(Debug, Clone)]
struct Window {
    /// Updates per window (W).
    len: u32,
    /// Updates done in this window (k < W between calls).
    k: u32,
    /// The step the window started at (`a_τ = td^(τ − base)`).
    base: u64,
    /// Steps a window may span (`τ − base < len_ms`).
    len_ms: u64,
    /// Sign of the nonzero increments of this window (0: none yet).
    sign: i8,
    /// A column sum passed [`LEVEL_LIMIT`]: restart at the next step.
    restart: bool,
    /// `G[0..=k]`.
    g: Vec<f64>,
    /// `D^k`, `k ≤ W`.
    pw: Vec<f64>,
    /// `D^(−k)`.
    pinv: Vec<f64>,
    /// `td^d`, `d ≤ len_ms`.
    tpow: Vec<f64>,
    /// `td^(−d)`.
    tinv: Vec<f64>,
    /// Row k (`npad` values): each column's sum `CA` when update k−1 was
    /// done, i.e. the level that update k−1 saw (row 0 is zero).
    hist: AVec,
    /// Tests: never take the fold's shortcut for windows of zero
    /// increments (they compare it with the general fold bit for bit).
    #[cfg(test)]
    general_fold: bool,
}

impl Window {
    /// Whether the folds take the zero-increment shortcut: only zero
    /// increments so far (`G ≡ 0`), unless a test turned it off.
    #[inline(always)]
    fn still(&self) -> bool {
        #[cfg(test)]
        if self.general_fold {
            return false;
        }
        self.sign == 0
    }
}

/// See the module documentation.
#[derive(Debug, Clone)]
pub(crate) struct LazyEngine {
    n_pre: usize,
    n_post: usize,
    /// `padded(n_post)`.
    npad: usize,
    /// Lines per row.
    nb: usize,
    rule: Rule,
    /// Line (i, b) at `(i × nb + b) × LINE`.
    syn: AVec,
    /// 1.0 where a synapse exists, 0.0 elsewhere, at `i × npad + j`; `None`
    /// when all-to-all.
    present: Option<AVec>,
    /// Presence of the lanes of a row's last line (all-to-all: 1 below
    /// `n_post`, 0 in the padding).
    tail: [f64; LANE],
    /// Update index of each row's last touch.
    row_m: Vec<u32>,
    /// `G[row_m]`.
    row_g: Vec<f64>,
    /// The row trace factor `r_i`.
    row_r: Vec<f64>,
    /// `CA_j` (padded).
    col_a: AVec,
    /// `CB_j`.
    col_b: AVec,
    /// The column's last [`RECORDS`] spike periods, newest first, at
    /// `r × npad + j`: update index K_r (0 when none in the window) ...
    rec_k: Vec<u32>,
    /// ... `G[K_r]` ...
    rec_g: AVec,
    /// ... and the jump of `CA_j` in that period.
    rec_c: AVec,
    /// Per-step scratch: `A− × D^(−k) × x_post_j`.
    lv: AVec,
    /// Per-step scratch: `G[k] − G[K0_j]`.
    dg0: AVec,
    win: Window,
    isa: Isa,
}

/// Per-row constants of a fold.
#[derive(Debug, Clone, Copy)]
struct RowSc {
    /// `A+ × r_i`.
    ar: f64,
    /// `G[now]`.
    gn: f64,
    /// `G[now] − G[m]`.
    dgm: f64,
    w_min: f64,
    w_max: f64,
    /// The window has had only zero increments (frozen, or no dopamine):
    /// `G ≡ 0`, so every fold leaves `w` as it is, bit for bit.
    still: bool,
}

/// What the slow (exact, per-update) path of a line needs.
#[derive(Debug, Clone, Copy)]
struct Deep<'a> {
    hist: &'a [f64],
    g: &'a [f64],
    npad: usize,
    /// The row's last touch.
    m: usize,
    /// Now.
    n: usize,
}

const ONE8: [f64; LANE] = [1.0; LANE];
#[cfg(test)]
thread_local! {
    /// Test counters, per thread: lines that took the second stage, lines
    /// that took the per-update path, window restarts.
    pub(crate) static PATHS: std::cell::Cell<[u64; 3]> = const { std::cell::Cell::new([0; 3]) };
}

#[cfg(test)]
fn count(path: usize) {
    PATHS.with(|p| {
        let mut v = p.get();
        v[path] += 1;
        p.set(v);
    });
}

#[inline(always)]
fn part(ln: &[f64; LINE], q: usize) -> &[f64; LANE] {
    ln[q * LANE..(q + 1) * LANE].try_into().expect("8 lanes")
}

#[inline(always)]
fn part_mut(ln: &mut [f64; LINE], q: usize) -> &mut [f64; LANE] {
    (&mut ln[q * LANE..(q + 1) * LANE])
        .try_into()
        .expect("8 lanes")
}

/// A line's fold: the new weights and eligibilities (window units `F`)
/// and what the second stage needs.
#[derive(Debug, Clone, Copy)]
struct Folded<V: V8> {
    w: V,
    f: V,
    /// The unclipped new weight.
    wl: V,
    /// The part of the change after the crossing (last period only).
    q: V,
    /// `G[n] − G[max(K0, m)]`.
    dq0: V,
    /// F before the last spike period.
    fb0: V,
    e0: V,
    /// Some lane crossed zero before its column's last spike period.
    older: bool,
}

/// One line (8 synapses of a row) from the row's last touch to now,
/// assuming a crossing in the column's last spike period at the latest
/// (see [`Folded::older`]). `nar` is `−ar`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn fold<V: V8, const INC_POS: bool, const APOS: bool>(
    ln: &[f64; LINE],
    ar: V,
    nar: V,
    ca: V,
    cb: V,
    c0: V,
    dg0: V,
    sc: &RowSc,
) -> Folded<V> {
    let (w, e0) = (V::load(part(ln, 0)), V::load(part(ln, 1)));
    let (sa, sb) = (V::load(part(ln, 2)), V::load(part(ln, 3)));
    let zero = V::splat(0.0);
    let dgm = V::splat(sc.dgm);
    let da = ca.sub(sa);
    let f = ar.fma(da, e0);
    let t = V::splat(sc.gn).fma(da, sb.sub(cb));
    let wl = w.add(ar.fma(t, e0.mul(dgm)));
    // G[n] − G[max(K0, m)]: G is monotone within a window.
    let dq0 = clamp_dq::<V, INC_POS>(dgm, dg0);
    let crossed = if APOS { f.ge(zero) } else { f.le(zero) };
    let q = V::select(crossed, f.mul(dq0), zero);
    let wn = bounded::<V, INC_POS, APOS>(wl, q, sc);
    // F before the last period: of E's sign unless the crossing is older.
    let fb0 = nar.fma(c0, f);
    let older = if APOS {
        V::and(e0.lt(zero), fb0.ge(zero))
    } else {
        V::and(e0.gt(zero), fb0.le(zero))
    };
    Folded {
        w: wn,
        f,
        wl,
        q,
        dq0,
        fb0,
        e0,
        older: V::any(older),
    }
}

/// `G[n] − G[max(K, m)]` from `dgm = G[n] − G[m]` and `dg = G[n] − G[K]`.
#[inline(always)]
fn clamp_dq<V: V8, const INC_POS: bool>(dgm: V, dg: V) -> V {
    if INC_POS {
        V::upper(dgm, dg)
    } else {
        V::lower(dgm, dg)
    }
}

/// The weight after a unimodal path of total change `wl − w` whose part
/// after the turn is `q`, clipped at every update.
#[inline(always)]
fn bounded<V: V8, const INC_POS: bool, const APOS: bool>(wl: V, q: V, sc: &RowSc) -> V {
    let (lo, hi) = (V::splat(sc.w_min), V::splat(sc.w_max));
    if INC_POS == APOS {
        V::upper(hi, V::lower(lo, wl.sub(q)).add(q))
    } else {
        V::lower(lo, V::upper(hi, wl.sub(q)).add(q))
    }
}

/// The exact slow path of one line: the path update by update, from the
/// column levels of the window (see the module documentation).
#[inline(always)]
fn deep_fold<V: Lanes, const INC_POS: bool, const APOS: bool>(
    ln: &[f64; LINE],
    ar: V,
    col: usize,
    sc: &RowSc,
    d: &Deep,
) -> V {
    let (w, e0, sa) = (
        V::load(part(ln, 0)),
        V::load(part(ln, 1)),
        V::load(part(ln, 2)),
    );
    let zero = V::splat(0.0);
    let mut first = zero;
    let mut second = zero;
    for k in d.m..d.n {
        let level = V::load(lane8(d.hist, (k + 1) * d.npad + col));
        let f = ar.fma(level.sub(sa), e0);
        let inc = V::splat(d.g[k + 1] - d.g[k]).mul(f);
        let before = if APOS { f.lt(zero) } else { f.gt(zero) };
        first = first.add(V::select(before, inc, zero));
        second = second.add(V::select(before, zero, inc));
    }
    let (lo, hi) = (V::splat(sc.w_min), V::splat(sc.w_max));
    if INC_POS == APOS {
        V::upper(hi, V::lower(lo, w.add(first)).add(second))
    } else {
        V::lower(lo, V::upper(hi, w.add(first)).add(second))
    }
}

/// The lane type of each instruction set, with its out-of-line slow path
/// (compiled with the same target features).
trait Lanes: V8 {
    fn deep<const INC_POS: bool, const APOS: bool>(
        ln: &[f64; LINE],
        ar: Self,
        col: usize,
        sc: &RowSc,
        d: &Deep,
    ) -> Self;
}

impl Lanes for P8 {
    #[cold]
    #[inline(never)]
    fn deep<const INC_POS: bool, const APOS: bool>(
        ln: &[f64; LINE],
        ar: Self,
        col: usize,
        sc: &RowSc,
        d: &Deep,
    ) -> Self {
        deep_fold::<P8, INC_POS, APOS>(ln, ar, col, sc, d)
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn deep_avx2<const INC_POS: bool, const APOS: bool>(
    ln: &[f64; LINE],
    ar: A2,
    col: usize,
    sc: &RowSc,
    d: &Deep,
) -> A2 {
    deep_fold::<A2, INC_POS, APOS>(ln, ar, col, sc, d)
}

#[cfg(target_arch = "x86_64")]
impl Lanes for A2 {
    #[cold]
    #[inline(never)]
    fn deep<const INC_POS: bool, const APOS: bool>(
        ln: &[f64; LINE],
        ar: Self,
        col: usize,
        sc: &RowSc,
        d: &Deep,
    ) -> Self {
        // SAFETY: `A2` values exist only on CPUs with AVX2 and FMA.
        unsafe { deep_avx2::<INC_POS, APOS>(ln, ar, col, sc, d) }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn deep_avx512<const INC_POS: bool, const APOS: bool>(
    ln: &[f64; LINE],
    ar: A5,
    col: usize,
    sc: &RowSc,
    d: &Deep,
) -> A5 {
    deep_fold::<A5, INC_POS, APOS>(ln, ar, col, sc, d)
}

#[cfg(target_arch = "x86_64")]
impl Lanes for A5 {
    #[cold]
    #[inline(never)]
    fn deep<const INC_POS: bool, const APOS: bool>(
        ln: &[f64; LINE],
        ar: Self,
        col: usize,
        sc: &RowSc,
        d: &Deep,
    ) -> Self {
        // SAFETY: `A5` values exist only on CPUs with AVX-512F.
        unsafe { deep_avx512::<INC_POS, APOS>(ln, ar, col, sc, d) }
    }
}

/// The column vectors a row touch reads.
#[derive(Debug, Clone, Copy)]
struct Cols<'a> {
    a: &'a [f64],
    b: &'a [f64],
    /// The spike-period records (`RECORDS × npad`).
    rec_c: &'a [f64],
    rec_g: &'a [f64],
    dg0: &'a [f64],
    lv: &'a [f64],
    npad: usize,
}

/// The column values of one line.
#[derive(Debug, Clone, Copy)]
struct ColLine<'a> {
    a: &'a [f64; LANE],
    b: &'a [f64; LANE],
    c0: &'a [f64; LANE],
    dg0: &'a [f64; LANE],
    lv: &'a [f64; LANE],
    /// The records, for the older periods: `rec_*[r × npad + c..]`.
    rec_c: &'a [f64],
    rec_g: &'a [f64],
    npad: usize,
    c: usize,
}

impl<'a> Cols<'a> {
    #[inline(always)]
    fn line(&self, c: usize) -> ColLine<'a> {
        ColLine {
            a: lane8(self.a, c),
            b: lane8(self.b, c),
            c0: lane8(self.rec_c, c),
            dg0: lane8(self.dg0, c),
            lv: lane8(self.lv, c),
            rec_c: self.rec_c,
            rec_g: self.rec_g,
            npad: self.npad,
            c,
        }
    }

    /// The lines, in order.
    #[inline(always)]
    fn lines(&self, nb: usize) -> impl Iterator<Item = ColLine<'a>> {
        let n = nb * LANE;
        let (a, _) = self.a[..n].as_chunks::<LANE>();
        let (b, _) = self.b[..n].as_chunks::<LANE>();
        let (c0, _) = self.rec_c[..n].as_chunks::<LANE>();
        let (dg0, _) = self.dg0[..n].as_chunks::<LANE>();
        let (lv, _) = self.lv[..n].as_chunks::<LANE>();
        let (rec_c, rec_g, npad) = (self.rec_c, self.rec_g, self.npad);
        a.iter().zip(b).zip(c0).zip(dg0).zip(lv).enumerate().map(
            move |(i, ((((a, b), c0), dg0), lv))| ColLine {
                a,
                b,
                c0,
                dg0,
                lv,
                rec_c,
                rec_g,
                npad,
                c: i * LANE,
            },
        )
    }
}

#[inline(always)]
fn lane8(v: &[f64], c: usize) -> &[f64; LANE] {
    v[c..c + LANE].try_into().expect("8 lanes")
}

/// `A+ r_i` and its negation per lane (0 where no synapse).
#[inline(always)]
fn row_factors<V: Lanes, const MASKED: bool>(ar: f64, pr: &[f64; LANE]) -> (V, V) {
    if MASKED {
        let p = V::load(pr);
        (V::splat(ar).mul(p), V::splat(-ar).mul(p))
    } else {
        (V::splat(ar), V::splat(-ar))
    }
}

/// The fold of one line, slow path included: `(w, F)`.
#[inline(always)]
fn fold_line<V: Lanes, const INC_POS: bool, const APOS: bool, const MASKED: bool>(
    ln: &[f64; LINE],
    pr: &[f64; LANE],
    c: usize,
    col: &ColLine,
    sc: &RowSc,
    deep: &Deep,
) -> (V, V) {
    let (ar, nar) = row_factors::<V, MASKED>(sc.ar, pr);
    if sc.still {
        // G ≡ 0 in this window (a window holds increments of one sign, a
        // zero one after others restarts it): the unclipped change T and
        // the post-crossing part Q are zeros, the clipping gives w back, so
        // the general fold below returns w bit for bit; only F changes.
        let da = V::load(col.a).sub(V::load(part(ln, 2)));
        return (V::load(part(ln, 0)), ar.fma(da, V::load(part(ln, 1))));
    }
    let (ca, cb) = (V::load(col.a), V::load(col.b));
    let (c0, dg0) = (V::load(col.c0), V::load(col.dg0));
    let r = fold::<V, INC_POS, APOS>(ln, ar, nar, ca, cb, c0, dg0, sc);
    let mut w = r.w;
    if r.older {
        #[cfg(test)]
        count(0);
        // A crossing in an older spike period: walk the column's records.
        let zero = V::splat(0.0);
        let dgm = V::splat(sc.dgm);
        let gn = V::splat(sc.gn);
        let neg = if APOS { r.e0.lt(zero) } else { r.e0.gt(zero) };
        let (mut fb, mut dq, mut q) = (r.fb0, r.dq0, r.q);
        let mut resolved = false;
        for rec in 1..RECORDS {
            let off = rec * col.npad + col.c;
            let dq_r = clamp_dq::<V, INC_POS>(dgm, gn.sub(V::load(lane8(col.rec_g, off))));
            let on = if APOS { fb.ge(zero) } else { fb.le(zero) };
            q = q.add(V::select(on, fb.mul(dq_r.sub(dq)), zero));
            fb = nar.fma(V::load(lane8(col.rec_c, off)), fb);
            dq = dq_r;
            let older = if APOS { fb.ge(zero) } else { fb.le(zero) };
            if !V::any(V::and(neg, older)) {
                resolved = true;
                break;
            }
        }
        w = if resolved {
            bounded::<V, INC_POS, APOS>(r.wl, q, sc)
        } else {
            #[cfg(test)]
            count(1);
            V::deep::<INC_POS, APOS>(ln, ar, c, sc, deep)
        };
    }
    (w, r.f)
}

/// A row touch of one line: fold, LTD, new marks, delivery.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn touch_line<V: Lanes, const INC_POS: bool, const APOS: bool, const MASKED: bool>(
    ln: &mut [f64; LINE],
    pr: &[f64; LANE],
    c: usize,
    col: &ColLine,
    sc: &RowSc,
    gain: f64,
    deep: &Deep,
    sy: &mut [f64; LANE],
) {
    let (mut w, f) = fold_line::<V, INC_POS, APOS, MASKED>(ln, pr, c, col, sc, deep);
    let mut e = f.add(V::load(col.lv));
    if MASKED {
        let absent = V::load(pr).eq(V::splat(0.0));
        w = V::select(absent, V::splat(0.0), w);
        e = V::select(absent, V::splat(0.0), e);
    }
    w.store(part_mut(ln, 0));
    e.store(part_mut(ln, 1));
    *part_mut(ln, 2) = *col.a;
    *part_mut(ln, 3) = *col.b;
    V::load(sy).add(V::splat(gain).mul(w)).store(sy);
}

/// A line brought to the present without LTD: weights and eligibilities
/// (`flush(F × D^k)`), as a full synchronisation stores them.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn sync_line<V: Lanes, const INC_POS: bool, const APOS: bool, const MASKED: bool>(
    ln: &[f64; LINE],
    pr: &[f64; LANE],
    c: usize,
    col: &ColLine,
    sc: &RowSc,
    pwk: f64,
    deep: &Deep,
) -> (V, V) {
    let (mut w, f) = fold_line::<V, INC_POS, APOS, MASKED>(ln, pr, c, col, sc, deep);
    let zero = V::splat(0.0);
    let mut e = f.mul(V::splat(pwk));
    // flush: |e| < FLUSH_BELOW → 0.
    let fl = V::splat(crate::engine::FLUSH_BELOW);
    let tiny = V::and(e.lt(fl), zero.sub(fl).lt(e));
    e = V::select(tiny, zero, e);
    if MASKED {
        let absent = V::load(pr).eq(zero);
        w = V::select(absent, zero, w);
        e = V::select(absent, zero, e);
    }
    (w, e)
}

impl LazyEngine {
    pub(crate) fn new(
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        w_init: f64,
        exists: Option<&[bool]>,
    ) -> Self {
        let npad = padded(n_post);
        let nb = npad / LANE;
        let mut syn = AVec::zeros(n_pre * nb * LINE);
        let present = exists.map(|m| {
            let mut p = AVec::zeros(n_pre * npad);
            for i in 0..n_pre {
                for j in 0..n_post {
                    if m[i * n_post + j] {
                        p[i * npad + j] = 1.0;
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
        let mut tail = [0.0; LANE];
        for (l, t) in tail.iter_mut().enumerate() {
            if (nb - 1) * LANE + l < n_post {
                *t = 1.0;
            }
        }
        let pw = powers(rule.decay, MAX_WINDOW);
        let len = pw.len() - 1;
        let tpow = powers(rule.trace_decay, MAX_WINDOW_MS);
        let len_ms = tpow.len() - 1;
        LazyEngine {
            n_pre,
            n_post,
            npad,
            nb,
            rule,
            syn,
            present,
            tail,
            row_m: vec![0; n_pre],
            row_g: vec![0.0; n_pre],
            row_r: vec![0.0; n_pre],
            col_a: AVec::zeros(npad),
            col_b: AVec::zeros(npad),
            rec_k: vec![0; RECORDS * npad],
            rec_g: AVec::zeros(RECORDS * npad),
            rec_c: AVec::zeros(RECORDS * npad),
            lv: AVec::zeros(npad),
            dg0: AVec::zeros(npad),
            win: Window {
                len: len.max(1) as u32,
                k: 0,
                base: 0,
                len_ms: len_ms.max(1) as u64,
                sign: 0,
                restart: false,
                g: vec![0.0; len.max(1) + 1],
                pinv: pw.iter().map(|p| 1.0 / p).collect(),
                pw,
                tinv: tpow.iter().map(|p| 1.0 / p).collect(),
                tpow,
                hist: AVec::zeros((len.max(1) + 1) * npad),
                #[cfg(test)]
                general_fold: false,
            },
            isa: detect(),
        }
    }

    /// Rebuilds an engine from [`SynapseEngine::encode`]'s bytes; `t` is
    /// the network's time (the next step).
    pub(crate) fn decode(
        r: &mut Reader,
        t: u64,
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        exists: Option<&[bool]>,
    ) -> Result<Self, StateError> {
        let bad = |what: &str| StateError::Malformed(format!("lazy engine: {what}"));
        let mut e = LazyEngine::new(n_pre, n_post, rule, 0.0, exists);
        let (npad, nb) = (e.npad, e.nb);
        let base = r.u64("lazy window base")?;
        let k = r.u32("lazy window position")?;
        let sign = r.u8("lazy segment sign")? as i8;
        let restart = r.u8("lazy restart flag")?;
        if k >= e.win.len {
            return Err(bad(&format!(
                "window position {k} is not below the window length {}",
                e.win.len
            )));
        }
        if !(-1..=1).contains(&sign) || restart > 1 {
            return Err(bad("segment sign or restart flag out of range"));
        }
        if base > t || (rule.plastic && t - base > e.win.len_ms) {
            return Err(bad(&format!("window base {base} does not fit time {t}")));
        }
        let ku = k as usize;
        let g = r.f64s("lazy prefix sums", ku + 1)?;
        if g.iter().any(|x| !x.is_finite()) || g[0] != 0.0 {
            return Err(bad("prefix sums are not finite"));
        }
        let hist = r.f64s("lazy column levels", (ku + 1) * npad)?;
        let row_m = r.u32s("lazy row marks", n_pre)?;
        let row_r = r.f64s("lazy row trace factors", n_pre)?;
        let col_a = r.f64s("lazy column sums", npad)?;
        let col_b = r.f64s("lazy column sums", npad)?;
        let rec_k = r.u32s("lazy column periods", RECORDS * npad)?;
        let rec_c = r.f64s("lazy column jumps", RECORDS * npad)?;
        let syn = r.f64s("lazy synapses", n_pre * nb * LINE)?;
        if row_m.iter().chain(&rec_k).any(|&m| m > k)
            || (npad..RECORDS * npad).any(|x| rec_k[x] > rec_k[x - npad])
        {
            return Err(bad("synchronisation mark past the present"));
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&hist) && finite(&row_r) && finite(&col_b) && finite(&syn)) {
            return Err(bad("non-finite value"));
        }
        if row_r.iter().any(|&x| x < 0.0)
            || rec_c.iter().any(|&x| !(x >= 0.0 && x.is_finite()))
            || (0..npad).any(|j| !(col_a[j] >= rec_c[j] && col_a[j].is_finite()))
        {
            return Err(bad("negative trace factor or inconsistent column sums"));
        }
        e.win.base = base;
        e.win.k = k;
        e.win.sign = sign;
        e.win.restart = restart == 1;
        e.win.g[..=ku].copy_from_slice(&g);
        e.win.hist[..(ku + 1) * npad].copy_from_slice(&hist);
        for i in 0..n_pre {
            e.row_m[i] = row_m[i];
            e.row_g[i] = g[row_m[i] as usize];
        }
        e.row_r = row_r;
        for (x, &kk) in rec_k.iter().enumerate() {
            e.rec_g[x] = g[kk as usize];
        }
        e.rec_k = rec_k;
        e.rec_c.copy_from_slice(&rec_c);
        e.col_a.copy_from_slice(&col_a);
        e.col_b.copy_from_slice(&col_b);
        e.syn.copy_from_slice(&syn);
        for i in 0..n_pre {
            for j in n_post..npad {
                let s = slot(nb, i, j);
                if (0..4).any(|q| e.syn[s + q * LANE] != 0.0) {
                    return Err(bad("padding is not zero"));
                }
            }
        }
        let (w, el) = (e.weights(), e.eligibility());
        crate::engine::check_weights(&w, &el, &rule, exists)?;
        Ok(e)
    }

    /// Never takes the fold's zero-increment shortcut (tests compare the
    /// two bit for bit).
    #[cfg(test)]
    pub(crate) fn force_general_fold(&mut self) {
        self.win.general_fold = true;
    }

    /// Uses only the portable code paths (tests compare them with the
    /// SIMD ones bit for bit).
    #[cfg(test)]
    pub(crate) fn force_portable(&mut self) {
        self.isa = Isa::Portable;
    }

    /// Uses AVX2 at most (tests run the AVX2 kernels on AVX-512 machines).
    #[cfg(test)]
    pub(crate) fn force_avx2_at_most(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if self.isa == Isa::Avx512 {
            self.isa = Isa::Avx2;
        }
    }

    fn fill_dg0(&mut self) {
        dg0_values(
            self.win.g[self.win.k as usize],
            &self.rec_g[..self.npad],
            &mut self.dg0,
        );
    }

    /// Everything but the lines, borrowed.
    fn view(&self) -> View<'_> {
        self.view_with(&self.dg0)
    }

    /// [`Self::view`] with another `dg0` scratch.
    fn view_with<'a>(&'a self, dg0: &'a [f64]) -> View<'a> {
        View {
            rule: &self.rule,
            win: &self.win,
            row_m: &self.row_m,
            row_g: &self.row_g,
            row_r: &self.row_r,
            cols: Cols {
                a: &self.col_a,
                b: &self.col_b,
                rec_c: &self.rec_c,
                rec_g: &self.rec_g,
                dg0,
                lv: &self.lv,
                npad: self.npad,
            },
            present: self.present.as_deref(),
            tail: &self.tail,
            n_pre: self.n_pre,
            n_post: self.n_post,
            nb: self.nb,
            npad: self.npad,
        }
    }

    /// Weights (`w`) or eligibilities brought to the present, row-major.
    // Inlined into the `target_feature` entry points, as `restart_inner`:
    // otherwise the SIMD intrinsics stay out-of-line calls.
    #[inline(always)]
    fn synced_copy<V: Lanes>(&self, want_w: bool) -> Vec<f64> {
        // Its own `dg0` scratch, so that nothing of `self` changes (and
        // nothing is cloned).
        let mut dg0 = AVec::zeros(self.npad);
        dg0_values(
            self.win.g[self.win.k as usize],
            &self.rec_g[..self.npad],
            &mut dg0,
        );
        let mut out = vec![0.0; self.n_pre * self.n_post];
        let n_post = self.n_post;
        let v = self.view_with(&dg0);
        let mut put = |i: usize, b: usize, w: &[f64; LANE], el: &[f64; LANE]| {
            let lanes = LANE.min(n_post - b * LANE);
            let src = if want_w { w } else { el };
            out[i * n_post + b * LANE..][..lanes].copy_from_slice(&src[..lanes]);
        };
        match (v.win.sign >= 0, v.rule.a_plus >= 0.0) {
            (true, true) => v.each_synced::<V, true, true>(&self.syn, &mut put),
            (true, false) => v.each_synced::<V, true, false>(&self.syn, &mut put),
            (false, true) => v.each_synced::<V, false, true>(&self.syn, &mut put),
            (false, false) => v.each_synced::<V, false, false>(&self.syn, &mut put),
        }
        out
    }

    /// Brings every synapse to the present and starts a new window at
    /// step `base` (see the module documentation).
    #[inline(always)]
    fn restart_inner<V: Lanes>(&mut self, base: u64) {
        #[cfg(test)]
        count(2);
        if self.rule.plastic {
            self.fill_dg0();
            let mut syn = std::mem::take(&mut self.syn);
            let v = self.view();
            match (v.win.sign >= 0, v.rule.a_plus >= 0.0) {
                (true, true) => v.sync_store::<V, true, true>(&mut syn),
                (true, false) => v.sync_store::<V, true, false>(&mut syn),
                (false, true) => v.sync_store::<V, false, true>(&mut syn),
                (false, false) => v.sync_store::<V, false, false>(&mut syn),
            }
            self.syn = syn;
        }
        let f = self.win.tpow[(base - self.win.base) as usize];
        for r in &mut self.row_r {
            *r = flush(*r * f);
        }
        self.row_m.fill(0);
        self.row_g.fill(0.0);
        self.col_a.fill(0.0);
        self.col_b.fill(0.0);
        self.rec_k.fill(0);
        self.rec_g.fill(0.0);
        self.rec_c.fill(0.0);
        self.win.hist[..self.npad].fill(0.0);
        self.win.k = 0;
        self.win.g[0] = 0.0;
        self.win.base = base;
        self.win.sign = 0;
        self.win.restart = false;
    }

    /// The step's column work, then its row touches (see
    /// [`SynapseEngine::pair_and_transmit`]).
    #[inline(always)]
    fn pass<V: Lanes>(
        &mut self,
        t: u64,
        pre: &[u32],
        post: &[u32],
        x_pre: &[f64],
        x_post: &[f64],
        syn: &mut [f64],
    ) {
        let plastic = self.rule.plastic;
        if !plastic {
            for &i in pre {
                deliver_row(&self.syn, i as usize, self.nb, self.rule.gain, syn);
            }
            return;
        }
        if self.win.restart || t - self.win.base >= self.win.len_ms {
            self.restart_inner::<V>(t);
        }
        let rel = (t - self.win.base) as usize;
        let k = self.win.k as usize;
        let gk = self.win.g[k];
        if !post.is_empty() {
            let c = self.win.tpow[rel] * self.win.pinv[k];
            let cg = c * gk;
            let npad = self.npad;
            for &j in post {
                let j = j as usize;
                if self.rec_k[j] != k as u32 {
                    for r in (1..RECORDS).rev() {
                        let (to, from) = (r * npad + j, (r - 1) * npad + j);
                        self.rec_k[to] = self.rec_k[from];
                        self.rec_g[to] = self.rec_g[from];
                        self.rec_c[to] = self.rec_c[from];
                    }
                    self.rec_k[j] = k as u32;
                    self.rec_g[j] = gk;
                    self.rec_c[j] = 0.0;
                }
                self.col_a[j] += c;
                self.col_b[j] += cg;
                self.rec_c[j] += c;
                if self.col_a[j] > LEVEL_LIMIT {
                    self.win.restart = true;
                }
            }
        }
        if pre.is_empty() {
            return;
        }
        let lvs = self.rule.a_minus * self.win.pinv[k];
        let n = self.npad;
        for (lv, &x) in self.lv[..n].iter_mut().zip(&x_post[..n]) {
            *lv = lvs * x;
        }
        // The folds of a window of zero increments read no `dg0`.
        if !self.win.still() {
            self.fill_dg0();
        }
        let syn = &mut syn[..self.npad];
        let mut lines = std::mem::take(&mut self.syn);
        {
            let v = self.view();
            for &i in pre {
                let i = i as usize;
                match (v.win.sign >= 0, v.rule.a_plus >= 0.0) {
                    (true, true) => v.touch::<V, true, true>(&mut lines, i, syn),
                    (true, false) => v.touch::<V, true, false>(&mut lines, i, syn),
                    (false, true) => v.touch::<V, false, true>(&mut lines, i, syn),
                    (false, false) => v.touch::<V, false, false>(&mut lines, i, syn),
                }
            }
        }
        self.syn = lines;
        let inv = self.win.tinv[rel];
        for &i in pre {
            let i = i as usize;
            let x = if self.rule.trace_add {
                x_pre[i] + 1.0
            } else {
                1.0
            };
            self.row_r[i] = x * inv;
            self.row_m[i] = k as u32;
            self.row_g[i] = gk;
        }
    }
}

/// Non-plastic delivery of row i: `syn_j += gain × w_ij`.
#[inline(always)]
fn deliver_row(lines: &[f64], i: usize, nb: usize, gain: f64, syn: &mut [f64]) {
    for b in 0..nb {
        let off = (i * nb + b) * LINE;
        let w: &[f64; LANE] = lines[off..off + LANE].try_into().expect("8");
        let sy: &mut [f64; LANE] = (&mut syn[b * LANE..b * LANE + LANE]).try_into().expect("8");
        for l in 0..LANE {
            sy[l] += gain * w[l];
        }
    }
}

/// Everything of an engine but its lines, borrowed (so that the lines can
/// be rewritten while the rest is read).
#[derive(Debug, Clone, Copy)]
struct View<'a> {
    rule: &'a Rule,
    win: &'a Window,
    row_m: &'a [u32],
    row_g: &'a [f64],
    row_r: &'a [f64],
    cols: Cols<'a>,
    present: Option<&'a [f64]>,
    tail: &'a [f64; LANE],
    n_pre: usize,
    n_post: usize,
    nb: usize,
    npad: usize,
}

impl View<'_> {
    #[inline(always)]
    fn row_sc(&self, i: usize) -> RowSc {
        let gn = self.win.g[self.win.k as usize];
        RowSc {
            ar: self.rule.a_plus * self.row_r[i],
            gn,
            dgm: gn - self.row_g[i],
            w_min: self.rule.w_min,
            w_max: self.rule.w_max,
            still: self.win.still(),
        }
    }

    #[inline(always)]
    fn deep(&self, i: usize) -> Deep<'_> {
        Deep {
            hist: &self.win.hist,
            g: &self.win.g,
            npad: self.npad,
            m: self.row_m[i] as usize,
            n: self.win.k as usize,
        }
    }

    /// The lines of the all-to-all rows that need no mask.
    #[inline(always)]
    fn full_lines(&self) -> usize {
        if self.n_post.is_multiple_of(LANE) {
            self.nb
        } else {
            self.nb - 1
        }
    }

    /// Row touch of row i (a pre spike): fold, LTD, delivery into `syn`.
    #[inline(always)]
    fn touch<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        lines: &mut [f64],
        i: usize,
        syn: &mut [f64],
    ) {
        let sc = self.row_sc(i);
        let deep = self.deep(i);
        let gain = self.rule.gain;
        let row = &mut lines[i * self.nb * LINE..(i + 1) * self.nb * LINE];
        let syn = &mut syn[..self.nb * LANE];
        let full = match self.present {
            Some(_) => 0,
            None => self.full_lines(),
        };
        let (lns, _) = row.as_chunks_mut::<LINE>();
        let (sys, _) = syn.as_chunks_mut::<LANE>();
        for (b, ((ln, sy), col)) in lns
            .iter_mut()
            .zip(sys.iter_mut())
            .zip(self.cols.lines(self.nb))
            .enumerate()
        {
            let c = b * LANE;
            if b < full {
                touch_line::<V, INC_POS, APOS, false>(ln, &ONE8, c, &col, &sc, gain, &deep, sy);
            } else {
                let pr = match self.present {
                    Some(p) => lane8(p, i * self.npad + c),
                    None => self.tail,
                };
                touch_line::<V, INC_POS, APOS, true>(ln, pr, c, &col, &sc, gain, &deep, sy);
            }
        }
    }

    /// Line (i, b) brought to the present: `(w, e)`. Needs the `dg0`
    /// scratch filled.
    #[inline(always)]
    fn synced_line<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        ln: &[f64; LINE],
        i: usize,
        b: usize,
        sc: &RowSc,
        deep: &Deep,
    ) -> (V, V) {
        let pwk = self.win.pw[self.win.k as usize];
        let c = b * LANE;
        let col = self.cols.line(c);
        match self.present {
            Some(p) => sync_line::<V, INC_POS, APOS, true>(
                ln,
                lane8(p, i * self.npad + c),
                c,
                &col,
                sc,
                pwk,
                deep,
            ),
            None if b >= self.full_lines() => {
                sync_line::<V, INC_POS, APOS, true>(ln, self.tail, c, &col, sc, pwk, deep)
            }
            None => sync_line::<V, INC_POS, APOS, false>(ln, &ONE8, c, &col, sc, pwk, deep),
        }
    }

    /// Every line brought to the present (`f(i, b, w, e)`), without
    /// storing. Needs the `dg0` scratch filled.
    #[inline(always)]
    fn each_synced<V: Lanes, const INC_POS: bool, const APOS: bool>(
        &self,
        lines: &[f64],
        mut f: impl FnMut(usize, usize, &[f64; LANE], &[f64; LANE]),
    ) {
        for i in 0..self.n_pre {
            let sc = self.row_sc(i);
            let deep = self.deep(i);
            for b in 0..self.nb {
                let off = (i * self.nb + b) * LINE;
                let ln: &[f64; LINE] = lines[off..off + LINE].try_into().expect("line");
                let (w, e) = self.synced_line::<V, INC_POS, APOS>(ln, i, b, &sc, &deep);
                let (mut wa, mut ea) = ([0.0; LANE], [0.0; LANE]);
                w.store(&mut wa);
                e.store(&mut ea);
                f(i, b, &wa, &ea);
            }
        }
    }

    /// Every line brought to the present and stored for a new window:
    /// `w`, `E = e`, `σA = σB = 0`. Needs the `dg0` scratch filled.
    #[inline(always)]
    fn sync_store<V: Lanes, const INC_POS: bool, const APOS: bool>(&self, lines: &mut [f64]) {
        for i in 0..self.n_pre {
            let sc = self.row_sc(i);
            let deep = self.deep(i);
            for b in 0..self.nb {
                let off = (i * self.nb + b) * LINE;
                let ln: &mut [f64; LINE] = (&mut lines[off..off + LINE]).try_into().expect("line");
                let (w, e) = self.synced_line::<V, INC_POS, APOS>(ln, i, b, &sc, &deep);
                w.store(part_mut(ln, 0));
                e.store(part_mut(ln, 1));
                ln[2 * LANE..].fill(0.0);
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
fn pass_avx2(
    e: &mut LazyEngine,
    t: u64,
    pre: &[u32],
    post: &[u32],
    x_pre: &[f64],
    x_post: &[f64],
    syn: &mut [f64],
) {
    e.pass::<A2>(t, pre, post, x_pre, x_post, syn)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
#[allow(clippy::too_many_arguments)]
fn pass_avx512(
    e: &mut LazyEngine,
    t: u64,
    pre: &[u32],
    post: &[u32],
    x_pre: &[f64],
    x_post: &[f64],
    syn: &mut [f64],
) {
    e.pass::<A5>(t, pre, post, x_pre, x_post, syn)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn restart_avx2(e: &mut LazyEngine, base: u64) {
    e.restart_inner::<A2>(base)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn restart_avx512(e: &mut LazyEngine, base: u64) {
    e.restart_inner::<A5>(base)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn copy_avx2(e: &LazyEngine, w: bool) -> Vec<f64> {
    e.synced_copy::<A2>(w)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn copy_avx512(e: &LazyEngine, w: bool) -> Vec<f64> {
    e.synced_copy::<A5>(w)
}

impl LazyEngine {
    fn restart(&mut self, base: u64) {
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx512` is chosen only when the CPU has AVX-512F, AVX2 and FMA.
            Isa::Avx512 => unsafe { restart_avx512(self, base) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx2` is chosen only when the CPU has AVX2 and FMA.
            Isa::Avx2 => unsafe { restart_avx2(self, base) },
            Isa::Portable => self.restart_inner::<P8>(base),
        }
    }

    fn copy(&self, w: bool) -> Vec<f64> {
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as in `restart`.
            Isa::Avx512 => unsafe { copy_avx512(self, w) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as in `restart`.
            Isa::Avx2 => unsafe { copy_avx2(self, w) },
            Isa::Portable => self.synced_copy::<P8>(w),
        }
    }
}

impl SynapseEngine for LazyEngine {
    fn pair_and_transmit(
        &mut self,
        t: u64,
        pre: &[u32],
        post: &[u32],
        x_pre: &[f64],
        x_post: &[f64],
        syn: &mut [f64],
    ) {
        if pre.is_empty() && (post.is_empty() || !self.rule.plastic) {
            // Still restart a window that has run out of steps, so that
            // `t − base` stays inside the tables.
            if self.rule.plastic && (self.win.restart || t - self.win.base >= self.win.len_ms) {
                self.restart(t);
            }
            return;
        }
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as in `restart`.
            Isa::Avx512 => unsafe { pass_avx512(self, t, pre, post, x_pre, x_post, syn) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as in `restart`.
            Isa::Avx2 => unsafe { pass_avx2(self, t, pre, post, x_pre, x_post, syn) },
            Isa::Portable => self.pass::<P8>(t, pre, post, x_pre, x_post, syn),
        }
    }

    fn update(&mut self, t: u64, inc: Option<f64>) {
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
        // A window holds increments of one sign, or only zeros (so that
        // folds over zero increments return the weights bit for bit).
        if self.win.sign != 0 && sign != self.win.sign {
            self.restart(t + 1);
        }
        if sign != 0 {
            self.win.sign = sign;
        }
        let k = self.win.k as usize;
        self.win.g[k + 1] = self.win.g[k] + inc * self.win.pw[k];
        self.win.k += 1;
        let npad = self.npad;
        self.win.hist[(k + 1) * npad..(k + 2) * npad].copy_from_slice(&self.col_a);
        if self.win.k == self.win.len {
            self.restart(t + 1);
        }
    }

    fn freeze(&mut self, t: u64) {
        if self.rule.plastic && self.win.sign != 0 {
            self.restart(t);
        }
    }

    fn weights(&self) -> Vec<f64> {
        self.copy(true)
    }

    fn eligibility(&self) -> Vec<f64> {
        self.copy(false)
    }

    fn encode(&self, w: &mut Writer) {
        let k = self.win.k as usize;
        w.u64(self.win.base);
        w.u32(self.win.k);
        w.u8(self.win.sign as u8);
        w.u8(self.win.restart as u8);
        w.f64s(&self.win.g[..=k]);
        w.f64s(&self.win.hist[..(k + 1) * self.npad]);
        for &m in &self.row_m {
            w.u32(m);
        }
        w.f64s(&self.row_r);
        w.f64s(&self.col_a);
        w.f64s(&self.col_b);
        for &m in &self.rec_k {
            w.u32(m);
        }
        w.f64s(&self.rec_c);
        w.f64s(&self.syn);
    }
}

/// Index of w(i, j) in `syn` (E, σA, σB follow at strides of `LANE`).
#[inline(always)]
fn slot(nb: usize, i: usize, j: usize) -> usize {
    (i * nb + j / LANE) * LINE + j % LANE
}
