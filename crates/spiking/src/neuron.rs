//! The Izhikevich neuron and its canonical integration scheme.
//!
//! # Scheme (Izhikevich 2003, the reference code)
//! One step covers 1 ms, `[k, k+1]`, with a constant input current `I`:
//!
//! ```text
//! v ← v + 0.5 × ((0.04 × v) × v + 5 × v + 140 − u + I)     // first 0.5 ms
//! v ← v + 0.5 × ((0.04 × v) × v + 5 × v + 140 − u + I)     // second 0.5 ms, same u
//! u ← u + a × (b × v − u)                                   // 1 ms, with the new v
//! if v ≥ 30:  spike (stamped k + 1 ms);  v ← c;  u ← u + d
//! ```
//!
//! in f64, each expression evaluated left to right exactly as written
//! (Rust never fuses a multiply and an add, and nothing here calls
//! `mul_add`), so the spike trains of `shared/reference/izhikevich_rs.json`
//! are reproduced spike for spike. Note that u is updated with the peak v
//! of a spiking step, before the reset, as in Izhikevich's code.

use crate::config::IzhikevichParams;
use crate::engine::{FLUSH_BELOW, flush};
use crate::simd::{Isa, V8, per_isa};

/// Advances one neuron by one 1 ms step with input `i`; returns whether it
/// spiked (after which `v = c` and `u` has been incremented by `d`).
#[inline(always)]
pub fn canonical_step(v: &mut f64, u: &mut f64, i: f64, p: &IzhikevichParams) -> bool {
    let mut vv = *v;
    let mut uu = *u;
    vv = vv + 0.5 * (0.04 * vv * vv + 5.0 * vv + 140.0 - uu + i);
    vv = vv + 0.5 * (0.04 * vv * vv + 5.0 * vv + 140.0 - uu + i);
    uu = uu + p.a * (p.b * vv - uu);
    let fired = vv >= 30.0;
    *v = if fired { p.c } else { vv };
    *u = if fired { uu + p.d } else { uu };
    fired
}

/// A population's per-neuron state, as one step changes it (each slice at
/// least as long as `v`).
#[derive(Debug)]
pub(crate) struct Cells<'a> {
    /// Membrane potentials; their length is the population's size.
    pub v: &'a mut [f64],
    /// Recovery variables.
    pub u: &'a mut [f64],
    /// Synaptic input pending for this step; the step consumes it (sets 0).
    pub syn: &'a mut [f64],
    /// STDP traces, still to be decayed for the previous step.
    pub trace: &'a mut [f64],
}

/// A population's input currents besides the synaptic ones (each slice at
/// least as long as the population).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Input<'a> {
    /// Constant drive per neuron.
    pub drive: &'a [f64],
    /// Noise mean per neuron.
    pub mean: &'a [f64],
    /// Noise standard deviation per neuron.
    pub std: &'a [f64],
    /// This step's standard normals; `None` when the population is
    /// noiseless (then the noise current is `mean`).
    pub z: Option<&'a [f64]>,
}

/// One population's part of a step, fused in one pass over its neurons:
/// the previous step's trace decay `x ← flush(x × td)` (deferred to here,
/// which is equivalent: nothing reads the traces in between), the input
/// current `drive + syn + (mean + std × z)` (`z` only when noisy, else
/// `drive + syn + mean`), the canonical update, and `syn ← 0`. The neurons
/// that fired are appended to `fired` in ascending order; `mask` is
/// scratch (one byte per 8 neurons at least).
pub(crate) fn population_step(
    cells: Cells,
    input: Input,
    td: f64,
    p: &IzhikevichParams,
    mask: &mut [u8],
    fired: &mut Vec<u32>,
) {
    step_at_most(cells, input, td, p, mask, fired, Isa::BEST);
}

per_isa! {
    avx512 ["avx512f"] avx2 ["avx2"]
    /// [`population_step`] on the best instruction set the CPU has, at most
    /// `cap`.
    fn step_at_most(
        cells: Cells<'_>,
        input: Input<'_>,
        td: f64,
        p: &IzhikevichParams,
        mask: &mut [u8],
        fired: &mut Vec<u32>,
        cap: Isa,
    ) where at most cap;
    |V| {
        if input.z.is_some() {
            step_lanes::<V, true>(cells, input, td, p, mask, fired)
        } else {
            step_lanes::<V, false>(cells, input, td, p, mask, fired)
        }
    }
}

/// The constants of the update, in lanes.
#[derive(Debug, Clone, Copy)]
struct Consts<V> {
    td: V,
    flush: V,
    k004: V,
    k5: V,
    k140: V,
    half: V,
    thirty: V,
    a: V,
    b: V,
    c: V,
    d: V,
    zero: V,
}

#[inline(always)]
fn at(s: &[f64], k: usize) -> &[f64; 8] {
    s[k..k + 8].try_into().expect("8 lanes")
}

#[inline(always)]
fn at_mut(s: &mut [f64], k: usize) -> &mut [f64; 8] {
    (&mut s[k..k + 8]).try_into().expect("8 lanes")
}

/// The step of `G` groups of 8 neurons from neuron `k` on, their
/// operations interleaved so that the long dependency chains overlap; the
/// spike mask of group `(k + 8h) / 8` goes to `masks`. The same IEEE
/// operations in the same order as [`canonical_step`] (none fused).
#[inline(always)]
fn groups<V: V8, const G: usize, const NOISY: bool>(
    k0: usize,
    s: &mut Cells,
    input: &Input,
    z: &[f64],
    c: &Consts<V>,
    masks: &mut [u8],
) {
    let mut vv = [c.zero; G];
    let mut uu = [c.zero; G];
    let mut i = [c.zero; G];
    for h in 0..G {
        let k = k0 + 8 * h;
        let x = V::load(at(s.trace, k)).mul(c.td);
        let tiny = x.abs().lt(c.flush);
        V::select(tiny, c.zero, x).store(at_mut(s.trace, k));
        let noise = if NOISY {
            V::load(at(input.mean, k)).add(V::load(at(input.std, k)).mul(V::load(at(z, k))))
        } else {
            V::load(at(input.mean, k))
        };
        i[h] = V::load(at(input.drive, k))
            .add(V::load(at(s.syn, k)))
            .add(noise);
        V::splat(0.0).store(at_mut(s.syn, k));
        vv[h] = V::load(at(s.v, k));
        uu[h] = V::load(at(s.u, k));
    }
    for _ in 0..2 {
        for h in 0..G {
            let q = c.k004.mul(vv[h]).mul(vv[h]);
            let q = q.add(c.k5.mul(vv[h]));
            let q = q.add(c.k140);
            let q = q.sub(uu[h]);
            let q = q.add(i[h]);
            vv[h] = vv[h].add(c.half.mul(q));
        }
    }
    for h in 0..G {
        let k = k0 + 8 * h;
        let un = uu[h].add(c.a.mul(c.b.mul(vv[h]).sub(uu[h])));
        let f = vv[h].ge(c.thirty);
        V::select(f, c.c, vv[h]).store(at_mut(s.v, k));
        V::select(f, un.add(c.d), un).store(at_mut(s.u, k));
        // No branch on the spike test here: a mispredicted one would
        // discard the dependency chains in flight.
        masks[k / 8] = V::bits(f);
    }
}

/// [`population_step`] on the lanes `V`: groups of 8 neurons (in pairs
/// where the lane type has the registers, see [`V8::CHAINS`]), then the
/// rest one by one with [`canonical_step`]; the spike masks give the fired
/// neurons.
#[inline(always)]
fn step_lanes<V: V8, const NOISY: bool>(
    mut s: Cells,
    input: Input,
    td: f64,
    p: &IzhikevichParams,
    masks: &mut [u8],
    fired: &mut Vec<u32>,
) {
    let n = s.v.len();
    assert!(s.u.len() >= n && s.syn.len() >= n && s.trace.len() >= n);
    assert!(input.drive.len() >= n && input.mean.len() >= n && input.std.len() >= n);
    let z: &[f64] = match input.z {
        Some(z) if NOISY => &z[..n],
        _ => &[],
    };
    let full = n / 8 * 8;
    let masks = &mut masks[..full / 8];
    let c = Consts {
        td: V::splat(td),
        flush: V::splat(FLUSH_BELOW),
        k004: V::splat(0.04),
        k5: V::splat(5.0),
        k140: V::splat(140.0),
        half: V::splat(0.5),
        thirty: V::splat(30.0),
        a: V::splat(p.a),
        b: V::splat(p.b),
        c: V::splat(p.c),
        d: V::splat(p.d),
        zero: V::splat(0.0),
    };
    let mut k = 0;
    if V::CHAINS >= 2 {
        while k + 16 <= full {
            groups::<V, 2, NOISY>(k, &mut s, &input, z, &c, masks);
            k += 16;
        }
    }
    while k < full {
        groups::<V, 1, NOISY>(k, &mut s, &input, z, &c, masks);
        k += 8;
    }
    for (g, &m) in masks.iter().enumerate() {
        let mut bits = m as u32;
        while bits != 0 {
            fired.push((g * 8) as u32 + bits.trailing_zeros());
            bits &= bits - 1;
        }
    }
    for k in full..n {
        s.trace[k] = flush(s.trace[k] * td);
        let noise = if NOISY {
            input.mean[k] + input.std[k] * z[k]
        } else {
            input.mean[k]
        };
        let i = input.drive[k] + s.syn[k] + noise;
        s.syn[k] = 0.0;
        if canonical_step(&mut s.v[k], &mut s.u[k], i, p) {
            fired.push(k as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step one neuron at a time, straight from the definitions.
    fn reference_step(s: Cells, input: Input, td: f64, p: &IzhikevichParams, fired: &mut Vec<u32>) {
        for k in 0..s.v.len() {
            s.trace[k] = flush(s.trace[k] * td);
            let noise = match input.z {
                Some(z) => input.mean[k] + input.std[k] * z[k],
                None => input.mean[k],
            };
            let i = input.drive[k] + s.syn[k] + noise;
            s.syn[k] = 0.0;
            if canonical_step(&mut s.v[k], &mut s.u[k], i, p) {
                fired.push(k as u32);
            }
        }
    }

    fn run(isa: Option<Isa>) -> Vec<u64> {
        let p = IzhikevichParams::REGULAR_SPIKING;
        let n = 37;
        let mut v: Vec<f64> = (0..n).map(|k| -70.0 + k as f64).collect();
        let mut u: Vec<f64> = v.iter().map(|v| 0.2 * v).collect();
        let drive: Vec<f64> = (0..n).map(|k| (k % 9) as f64).collect();
        let mean: Vec<f64> = (0..n).map(|k| (k % 3) as f64 - 1.0).collect();
        let std: Vec<f64> = (0..n).map(|k| (k % 4) as f64).collect();
        let mut trace: Vec<f64> = (0..n).map(|k| k as f64 / 37.0).collect();
        let mut mask = vec![0u8; n];
        let mut out = Vec::new();
        for t in 0..500 {
            let z: Vec<f64> = (0..n)
                .map(|k| (((k * 7 + t) % 23) as f64 - 11.0) / 4.0)
                .collect();
            let mut syn: Vec<f64> = (0..n).map(|k| ((k + t) % 5) as f64).collect();
            let mut fired = Vec::new();
            let cells = Cells {
                v: &mut v,
                u: &mut u,
                syn: &mut syn,
                trace: &mut trace,
            };
            let input = Input {
                drive: &drive,
                mean: &mean,
                std: &std,
                z: if t % 3 == 0 { None } else { Some(&z[..]) },
            };
            match isa {
                Some(isa) => step_at_most(cells, input, 0.99, &p, &mut mask, &mut fired, isa),
                None => reference_step(cells, input, 0.99, &p, &mut fired),
            }
            assert!(syn.iter().all(|&s| s == 0.0));
            out.extend(fired.iter().map(|&k| k as u64 + 1000 * t as u64));
            out.extend(v.iter().chain(&u).chain(&trace).map(|x| x.to_bits()));
        }
        out
    }

    #[test]
    fn every_instruction_set_agrees_with_the_reference_bit_for_bit() {
        let want = run(None);
        assert!(want.len() > 500 * 3 * 37);
        let mut forms = vec![Isa::Portable];
        #[cfg(target_arch = "x86_64")]
        forms.extend([Isa::Avx2, Isa::Avx512]);
        for isa in forms {
            assert!(run(Some(isa)) == want, "{isa:?}");
        }
    }
}
