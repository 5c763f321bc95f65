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

/// A population's per-neuron state, as one step changes it (each slice as
/// long as `v`).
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

/// A population's input currents besides the synaptic ones (each slice as
/// long as the population).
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

/// The arrays of the first neurons of a population in runs of `G` groups
/// of 8 neurons, every array equally long (in runs), so that the loops
/// over them need no bounds checks.
struct Groups<'a, const G: usize> {
    v: &'a mut [[[f64; 8]; G]],
    u: &'a mut [[[f64; 8]; G]],
    syn: &'a mut [[[f64; 8]; G]],
    trace: &'a mut [[[f64; 8]; G]],
    drive: &'a [[[f64; 8]; G]],
    mean: &'a [[[f64; 8]; G]],
    std: &'a [[[f64; 8]; G]],
    /// This step's normals (when noiseless, any array: it is not read).
    z: &'a [[[f64; 8]; G]],
    /// Each group's spike mask.
    masks: &'a mut [[u8; G]],
}

/// `x` as runs of two, and what is left (one or none).
#[inline(always)]
fn twos<T>(x: &mut [[T; 1]]) -> (&mut [[T; 2]], &mut [[T; 1]]) {
    let (two, one) = x.as_flattened_mut().as_chunks_mut();
    (two, one.as_chunks_mut().0)
}

/// [`twos`] of a shared slice.
#[inline(always)]
fn twos_ref<T>(x: &[[T; 1]]) -> (&[[T; 2]], &[[T; 1]]) {
    let (two, one) = x.as_flattened().as_chunks();
    (two, one.as_chunks().0)
}

impl<'a> Groups<'a, 1> {
    /// The groups of 8 of the first `8 × (n / 8)` neurons (every slice
    /// `n` long, `masks` at least `n / 8`).
    #[inline(always)]
    fn of(s: Cells<'a>, input: Input<'a>, z: &'a [f64], masks: &'a mut [u8]) -> Self {
        let count = s.v.len() / 8;
        Groups {
            v: s.v.as_chunks_mut().0.as_chunks_mut().0,
            u: s.u.as_chunks_mut().0.as_chunks_mut().0,
            syn: s.syn.as_chunks_mut().0.as_chunks_mut().0,
            trace: s.trace.as_chunks_mut().0.as_chunks_mut().0,
            drive: input.drive.as_chunks().0.as_chunks().0,
            mean: input.mean.as_chunks().0.as_chunks().0,
            std: input.std.as_chunks().0.as_chunks().0,
            z: z.as_chunks().0.as_chunks().0,
            masks: masks[..count].as_chunks_mut().0,
        }
    }

    /// The groups in pairs, and the last one when their number is odd.
    #[inline(always)]
    fn pairs(self) -> (Groups<'a, 2>, Groups<'a, 1>) {
        let (v, v1) = twos(self.v);
        let (u, u1) = twos(self.u);
        let (syn, syn1) = twos(self.syn);
        let (trace, trace1) = twos(self.trace);
        let (drive, drive1) = twos_ref(self.drive);
        let (mean, mean1) = twos_ref(self.mean);
        let (std, std1) = twos_ref(self.std);
        let (z, z1) = twos_ref(self.z);
        let (masks, masks1) = twos(self.masks);
        (
            Groups {
                v,
                u,
                syn,
                trace,
                drive,
                mean,
                std,
                z,
                masks,
            },
            Groups {
                v: v1,
                u: u1,
                syn: syn1,
                trace: trace1,
                drive: drive1,
                mean: mean1,
                std: std1,
                z: z1,
                masks: masks1,
            },
        )
    }
}

/// The step of every run of `G` groups, the operations of a run's groups
/// interleaved so that their long dependency chains overlap. The same
/// IEEE operations in the same order as [`canonical_step`] (none fused).
#[inline(always)]
fn step_groups<V: V8, const G: usize, const NOISY: bool>(a: Groups<G>, c: &Consts<V>) {
    for j in 0..a.v.len() {
        let mut vv = [c.zero; G];
        let mut uu = [c.zero; G];
        let mut i = [c.zero; G];
        for h in 0..G {
            let x = V::load(&a.trace[j][h]).mul(c.td);
            let tiny = x.abs().lt(c.flush);
            V::select(tiny, c.zero, x).store(&mut a.trace[j][h]);
            let noise = if NOISY {
                V::load(&a.mean[j][h]).add(V::load(&a.std[j][h]).mul(V::load(&a.z[j][h])))
            } else {
                V::load(&a.mean[j][h])
            };
            i[h] = V::load(&a.drive[j][h])
                .add(V::load(&a.syn[j][h]))
                .add(noise);
            c.zero.store(&mut a.syn[j][h]);
            vv[h] = V::load(&a.v[j][h]);
            uu[h] = V::load(&a.u[j][h]);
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
            let un = uu[h].add(c.a.mul(c.b.mul(vv[h]).sub(uu[h])));
            let f = vv[h].ge(c.thirty);
            V::select(f, c.c, vv[h]).store(&mut a.v[j][h]);
            V::select(f, un.add(c.d), un).store(&mut a.u[j][h]);
            // No branch on the spike test here: a mispredicted one would
            // discard the dependency chains in flight.
            a.masks[j][h] = V::bits(f);
        }
    }
}

/// [`population_step`] on the lanes `V`: groups of 8 neurons (in pairs
/// where the lane type has the registers, see [`V8::CHAINS`]), then the
/// rest one by one with [`canonical_step`]; the spike masks give the fired
/// neurons.
#[inline(always)]
fn step_lanes<V: V8, const NOISY: bool>(
    s: Cells,
    input: Input,
    td: f64,
    p: &IzhikevichParams,
    masks: &mut [u8],
    fired: &mut Vec<u32>,
) {
    let n = s.v.len();
    let z = match input.z {
        Some(z) if NOISY => z,
        _ => input.mean,
    };
    // Equal lengths, checked once, so that the loops need no bounds checks.
    assert!(s.u.len() == n && s.syn.len() == n && s.trace.len() == n);
    assert!(input.drive.len() == n && input.mean.len() == n && input.std.len() == n);
    assert!(z.len() == n && masks.len() >= n / 8);
    let full = n / 8 * 8;
    let count = full / 8;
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
    let Cells { v, u, syn, trace } = s;
    let groups = Groups::of(
        Cells {
            v: &mut *v,
            u: &mut *u,
            syn: &mut *syn,
            trace: &mut *trace,
        },
        input,
        z,
        &mut *masks,
    );
    if V::CHAINS >= 2 {
        let (pairs, last) = groups.pairs();
        step_groups::<V, 2, NOISY>(pairs, &c);
        step_groups::<V, 1, NOISY>(last, &c);
    } else {
        step_groups::<V, 1, NOISY>(groups, &c);
    }
    let s = Cells { v, u, syn, trace };
    let masks = &masks[..count];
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
