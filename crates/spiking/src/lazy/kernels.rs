//! The kernels of a row touch and of a synchronisation, on one line of 8
//! synapses at a time, written once over the lane type ([`V8`]).

#[cfg(test)]
use super::count;
use super::view::ColLine;
use super::{LANE, LINE, RECORDS};
#[cfg(target_arch = "x86_64")]
use crate::simd::{A2, A5};
use crate::simd::{P8, V8};

/// The `dg0` scratch: `G[k] − G[K0]` per column, from the window's prefix
/// sum now (`g_now`) and each column's `G[K0]`.
#[inline(always)]
pub(super) fn dg0_values(g_now: f64, rec_g: &[f64], out: &mut [f64]) {
    for (d, &g0) in out.iter_mut().zip(rec_g) {
        *d = g_now - g0;
    }
}

/// Per-row constants of a fold, and what its slow path needs.
#[derive(Debug, Clone, Copy)]
pub(super) struct RowSc<'a> {
    /// `A+ × r_i`.
    pub(super) ar: f64,
    /// `G[now]`.
    pub(super) gn: f64,
    /// `G[now] − G[m]`.
    pub(super) dgm: f64,
    pub(super) w_min: f64,
    pub(super) w_max: f64,
    /// The window has had only zero increments (frozen, or no dopamine):
    /// `G ≡ 0`, so every fold leaves `w` as it is, bit for bit.
    pub(super) still: bool,
    pub(super) deep: Deep<'a>,
}

/// What the slow (exact, per-update) path of a line needs.
#[derive(Debug, Clone, Copy)]
pub(super) struct Deep<'a> {
    pub(super) hist: &'a [f64],
    pub(super) g: &'a [f64],
    pub(super) npad: usize,
    /// The row's last touch.
    pub(super) m: usize,
    /// Now.
    pub(super) n: usize,
}

pub(super) const ONE8: [f64; LANE] = [1.0; LANE];

#[inline(always)]
fn part(ln: &[f64; LINE], q: usize) -> &[f64; LANE] {
    ln[q * LANE..(q + 1) * LANE].try_into().expect("8 lanes")
}

#[inline(always)]
pub(super) fn part_mut(ln: &mut [f64; LINE], q: usize) -> &mut [f64; LANE] {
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

/// `A+ r_i` and its negation, per lane (0 where no synapse).
#[derive(Debug, Clone, Copy)]
struct RowFactors<V> {
    ar: V,
    nar: V,
}

/// One line (8 synapses of a row) from the row's last touch to now,
/// assuming a crossing in the column's last spike period at the latest
/// (see [`Folded::older`]).
#[inline(always)]
fn fold<V: V8, const INC_POS: bool, const APOS: bool>(
    ln: &[f64; LINE],
    RowFactors { ar, nar }: RowFactors<V>,
    col: &ColLine,
    sc: &RowSc,
) -> Folded<V> {
    let (w, e0) = (V::load(part(ln, 0)), V::load(part(ln, 1)));
    let (sa, sb) = (V::load(part(ln, 2)), V::load(part(ln, 3)));
    let (ca, cb) = (V::load(col.a), V::load(col.b));
    let (c0, dg0) = (V::load(col.c0), V::load(col.dg0));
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
) -> V {
    let d = &sc.deep;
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
pub(super) trait Lanes: V8 {
    fn deep<const INC_POS: bool, const APOS: bool>(
        ln: &[f64; LINE],
        ar: Self,
        col: usize,
        sc: &RowSc,
    ) -> Self;
}

/// [`Lanes`] for a lane type: its `deep` is [`deep_fold`], cold and out of
/// line, compiled with the lane type's target features (none for the
/// portable form).
macro_rules! lanes {
    ($lane:ty) => {
        impl Lanes for $lane {
            #[cold]
            #[inline(never)]
            fn deep<const INC_POS: bool, const APOS: bool>(
                ln: &[f64; LINE],
                ar: Self,
                col: usize,
                sc: &RowSc,
            ) -> Self {
                deep_fold::<$lane, INC_POS, APOS>(ln, ar, col, sc)
            }
        }
    };
    ($lane:ty, [$($feature:tt),+]) => {
        #[cfg(target_arch = "x86_64")]
        impl Lanes for $lane {
            #[cold]
            #[inline(never)]
            fn deep<const INC_POS: bool, const APOS: bool>(
                ln: &[f64; LINE],
                ar: Self,
                col: usize,
                sc: &RowSc,
            ) -> Self {
                $(#[target_feature(enable = $feature)])+
                fn with_features<const INC_POS: bool, const APOS: bool>(
                    ln: &[f64; LINE],
                    ar: $lane,
                    col: usize,
                    sc: &RowSc,
                ) -> $lane {
                    deep_fold::<$lane, INC_POS, APOS>(ln, ar, col, sc)
                }
                // SAFETY: values of a SIMD lane type are made only inside
                // functions compiled with its features, which `per_isa!`
                // calls only on CPUs that have them, so this CPU has them.
                unsafe { with_features::<INC_POS, APOS>(ln, ar, col, sc) }
            }
        }
    };
}

lanes!(P8);
lanes!(A2, ["avx2", "fma"]);
lanes!(A5, ["avx512f", "avx2", "fma"]);

#[inline(always)]
pub(super) fn lane8(v: &[f64], c: usize) -> &[f64; LANE] {
    v[c..c + LANE].try_into().expect("8 lanes")
}

/// The [`RowFactors`] of a line whose synapses exist where `pr` is 1.
#[inline(always)]
fn row_factors<V: Lanes, const MASKED: bool>(ar: f64, pr: &[f64; LANE]) -> RowFactors<V> {
    if MASKED {
        let p = V::load(pr);
        RowFactors {
            ar: V::splat(ar).mul(p),
            nar: V::splat(-ar).mul(p),
        }
    } else {
        RowFactors {
            ar: V::splat(ar),
            nar: V::splat(-ar),
        }
    }
}

/// The fold of one line, slow path included: `(w, F)`.
#[inline(always)]
fn fold_line<V: Lanes, const INC_POS: bool, const APOS: bool, const MASKED: bool>(
    ln: &[f64; LINE],
    pr: &[f64; LANE],
    col: &ColLine,
    sc: &RowSc,
) -> (V, V) {
    let rf = row_factors::<V, MASKED>(sc.ar, pr);
    let RowFactors { ar, nar } = rf;
    if sc.still {
        // G ≡ 0 in this window (a window holds increments of one sign, a
        // zero one after others restarts it): the unclipped change T and
        // the post-crossing part Q are zeros, the clipping gives w back, so
        // the general fold below returns w bit for bit; only F changes.
        let da = V::load(col.a).sub(V::load(part(ln, 2)));
        return (V::load(part(ln, 0)), ar.fma(da, V::load(part(ln, 1))));
    }
    let r = fold::<V, INC_POS, APOS>(ln, rf, col, sc);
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
            V::deep::<INC_POS, APOS>(ln, ar, col.c, sc)
        };
    }
    (w, r.f)
}

/// A row touch of one line: fold, LTD, new marks, delivery.
#[inline(always)]
pub(super) fn touch_line<V: Lanes, const INC_POS: bool, const APOS: bool, const MASKED: bool>(
    ln: &mut [f64; LINE],
    pr: &[f64; LANE],
    col: &ColLine,
    sc: &RowSc,
    gain: f64,
    sy: &mut [f64; LANE],
) {
    let (mut w, f) = fold_line::<V, INC_POS, APOS, MASKED>(ln, pr, col, sc);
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
pub(super) fn sync_line<V: Lanes, const INC_POS: bool, const APOS: bool, const MASKED: bool>(
    ln: &[f64; LINE],
    pr: &[f64; LANE],
    col: &ColLine,
    sc: &RowSc,
    pwk: f64,
) -> (V, V) {
    let (mut w, f) = fold_line::<V, INC_POS, APOS, MASKED>(ln, pr, col, sc);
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

/// Non-plastic delivery of row i: `syn_j += gain × w_ij`.
#[inline(always)]
pub(super) fn deliver_row(lines: &[f64], i: usize, nb: usize, gain: f64, syn: &mut [f64]) {
    for b in 0..nb {
        let off = (i * nb + b) * LINE;
        let w: &[f64; LANE] = lines[off..off + LANE].try_into().expect("8");
        let sy: &mut [f64; LANE] = (&mut syn[b * LANE..b * LANE + LANE]).try_into().expect("8");
        for l in 0..LANE {
            sy[l] += gain * w[l];
        }
    }
}
