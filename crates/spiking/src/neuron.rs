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

/// One population's part of a step, fused in one pass over its neurons:
/// the previous step's trace decay `x ← flush(x × td)` (deferred to here,
/// which is equivalent: nothing reads the traces in between), the input
/// current `drive + syn + (mean + std × z)` (`z` only when noisy, else
/// `drive + syn + mean`), the canonical update, and `syn ← 0`. The neurons
/// that fired are appended to `fired` in ascending order; `mask` is scratch.
#[allow(clippy::too_many_arguments)]
pub(crate) fn population_step(
    v: &mut [f64],
    u: &mut [f64],
    drive: &[f64],
    mean: &[f64],
    std: &[f64],
    z: Option<&[f64]>,
    syn: &mut [f64],
    trace: &mut [f64],
    td: f64,
    p: &IzhikevichParams,
    mask: &mut [u8],
    fired: &mut Vec<u32>,
) {
    let n = v.len();
    assert!(u.len() == n && drive.len() >= n && mean.len() >= n && std.len() >= n);
    assert!(syn.len() >= n && trace.len() >= n && mask.len() >= n);
    assert!(z.is_none_or(|z| z.len() >= n));
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F; lengths are asserted above.
            unsafe {
                match z {
                    Some(z) => pop_avx512::<true>(
                        v, u, drive, mean, std, z, syn, trace, td, p, mask, fired,
                    ),
                    None => pop_avx512::<false>(
                        v,
                        u,
                        drive,
                        mean,
                        std,
                        &[],
                        syn,
                        trace,
                        td,
                        p,
                        mask,
                        fired,
                    ),
                }
            }
            return;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2.
            unsafe { pop_avx2(v, u, drive, mean, std, z, syn, trace, td, p, mask) };
            collect(mask, n, fired);
            return;
        }
    }
    pop_generic(v, u, drive, mean, std, z, syn, trace, td, p, mask);
    collect(mask, n, fired);
}

fn collect(mask: &[u8], n: usize, fired: &mut Vec<u32>) {
    for (k, &m) in mask[..n].iter().enumerate() {
        if m != 0 {
            fired.push(k as u32);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn pop_avx2(
    v: &mut [f64],
    u: &mut [f64],
    drive: &[f64],
    mean: &[f64],
    std: &[f64],
    z: Option<&[f64]>,
    syn: &mut [f64],
    trace: &mut [f64],
    td: f64,
    p: &IzhikevichParams,
    mask: &mut [u8],
) {
    pop_generic(v, u, drive, mean, std, z, syn, trace, td, p, mask)
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pop_generic(
    v: &mut [f64],
    u: &mut [f64],
    drive: &[f64],
    mean: &[f64],
    std: &[f64],
    z: Option<&[f64]>,
    syn: &mut [f64],
    trace: &mut [f64],
    td: f64,
    p: &IzhikevichParams,
    mask: &mut [u8],
) {
    let n = v.len();
    let (u, drive, mean, std) = (&mut u[..n], &drive[..n], &mean[..n], &std[..n]);
    let (syn, trace, mask) = (&mut syn[..n], &mut trace[..n], &mut mask[..n]);
    for k in 0..n {
        trace[k] = crate::engine::flush(trace[k] * td);
    }
    match z {
        Some(z) => {
            let z = &z[..n];
            for k in 0..n {
                let i = drive[k] + syn[k] + (mean[k] + std[k] * z[k]);
                syn[k] = 0.0;
                mask[k] = canonical_step(&mut v[k], &mut u[k], i, p) as u8;
            }
        }
        None => {
            for k in 0..n {
                let i = drive[k] + syn[k] + mean[k];
                syn[k] = 0.0;
                mask[k] = canonical_step(&mut v[k], &mut u[k], i, p) as u8;
            }
        }
    }
}

/// [`pop_generic`] with AVX-512 intrinsics, 8 neurons at a time: the same
/// IEEE operations in the same order, so the same bits; the spike mask
/// gives the fired neurons directly.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[allow(clippy::too_many_arguments)]
fn pop_avx512<const NOISY: bool>(
    v: &mut [f64],
    u: &mut [f64],
    drive: &[f64],
    mean: &[f64],
    std: &[f64],
    z: &[f64],
    syn: &mut [f64],
    trace: &mut [f64],
    td: f64,
    p: &IzhikevichParams,
    masks: &mut [u8],
    fired: &mut Vec<u32>,
) {
    use std::arch::x86_64::*;
    let n = v.len();
    let full = n / 8 * 8;
    assert!(masks.len() >= full / 8);
    let tdv = _mm512_set1_pd(td);
    let fl = _mm512_set1_pd(crate::engine::FLUSH_BELOW);
    let k004 = _mm512_set1_pd(0.04);
    let k5 = _mm512_set1_pd(5.0);
    let k140 = _mm512_set1_pd(140.0);
    let half = _mm512_set1_pd(0.5);
    let thirty = _mm512_set1_pd(30.0);
    let (a, b, c, d) = (
        _mm512_set1_pd(p.a),
        _mm512_set1_pd(p.b),
        _mm512_set1_pd(p.c),
        _mm512_set1_pd(p.d),
    );
    let zero = _mm512_setzero_pd();
    // Two independent groups of 8 per iteration, their operations
    // interleaved, so that the long dependency chains overlap.
    let pairs = full / 16 * 16;
    // SAFETY: every offset k + h·8 + 8 ≤ full ≤ n and every slice holds at
    // least n values (asserted by the caller; z only read when NOISY, then
    // len ≥ n); (k + h·8) / 8 < full / 8 ≤ masks.len() (asserted).
    unsafe {
        let step = |k0: usize,
                    groups: usize,
                    masks: &mut [u8],
                    trace: &mut [f64],
                    syn: &mut [f64],
                    v: &mut [f64],
                    u: &mut [f64]| {
            let mut vv = [zero; 2];
            let mut uu = [zero; 2];
            let mut i = [zero; 2];
            for h in 0..groups {
                let k = k0 + 8 * h;
                let tp = trace.as_mut_ptr().add(k);
                let x = _mm512_mul_pd(_mm512_loadu_pd(tp), tdv);
                let tiny = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(_mm512_abs_pd(x), fl);
                _mm512_storeu_pd(tp, _mm512_mask_blend_pd(tiny, x, zero));
                let noise = if NOISY {
                    _mm512_add_pd(
                        _mm512_loadu_pd(mean.as_ptr().add(k)),
                        _mm512_mul_pd(
                            _mm512_loadu_pd(std.as_ptr().add(k)),
                            _mm512_loadu_pd(z.as_ptr().add(k)),
                        ),
                    )
                } else {
                    _mm512_loadu_pd(mean.as_ptr().add(k))
                };
                let sp = syn.as_mut_ptr().add(k);
                i[h] = _mm512_add_pd(
                    _mm512_add_pd(_mm512_loadu_pd(drive.as_ptr().add(k)), _mm512_loadu_pd(sp)),
                    noise,
                );
                _mm512_storeu_pd(sp, zero);
                vv[h] = _mm512_loadu_pd(v.as_ptr().add(k));
                uu[h] = _mm512_loadu_pd(u.as_ptr().add(k));
            }
            for _ in 0..2 {
                for h in 0..groups {
                    let q = _mm512_mul_pd(_mm512_mul_pd(k004, vv[h]), vv[h]);
                    let q = _mm512_add_pd(q, _mm512_mul_pd(k5, vv[h]));
                    let q = _mm512_add_pd(q, k140);
                    let q = _mm512_sub_pd(q, uu[h]);
                    let q = _mm512_add_pd(q, i[h]);
                    vv[h] = _mm512_add_pd(vv[h], _mm512_mul_pd(half, q));
                }
            }
            for h in 0..groups {
                let k = k0 + 8 * h;
                let un = _mm512_add_pd(
                    uu[h],
                    _mm512_mul_pd(a, _mm512_sub_pd(_mm512_mul_pd(b, vv[h]), uu[h])),
                );
                let f = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(vv[h], thirty);
                _mm512_storeu_pd(v.as_mut_ptr().add(k), _mm512_mask_blend_pd(f, vv[h], c));
                _mm512_storeu_pd(
                    u.as_mut_ptr().add(k),
                    _mm512_mask_blend_pd(f, un, _mm512_add_pd(un, d)),
                );
                // No branch on the spike test here: a mispredicted one
                // would discard the dependency chains in flight.
                *masks.get_unchecked_mut(k / 8) = f;
            }
        };
        let mut k = 0;
        while k < pairs {
            step(k, 2, masks, trace, syn, v, u);
            k += 16;
        }
        if k < full {
            step(k, 1, masks, trace, syn, v, u);
        }
    }
    for (g, &m) in masks[..full / 8].iter().enumerate() {
        let mut bits = m as u32;
        while bits != 0 {
            fired.push((g * 8) as u32 + bits.trailing_zeros());
            bits &= bits - 1;
        }
    }
    for k in full..n {
        trace[k] = crate::engine::flush(trace[k] * td);
        let noise = if NOISY {
            mean[k] + std[k] * z[k]
        } else {
            mean[k]
        };
        let i = drive[k] + syn[k] + noise;
        syn[k] = 0.0;
        if canonical_step(&mut v[k], &mut u[k], i, p) {
            fired.push(k as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(simd: bool) -> Vec<u64> {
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
            let zz = if t % 3 == 0 { None } else { Some(&z[..]) };
            if simd {
                population_step(
                    &mut v, &mut u, &drive, &mean, &std, zz, &mut syn, &mut trace, 0.99, &p,
                    &mut mask, &mut fired,
                );
            } else {
                pop_generic(
                    &mut v, &mut u, &drive, &mean, &std, zz, &mut syn, &mut trace, 0.99, &p,
                    &mut mask,
                );
                collect(&mask, n, &mut fired);
            }
            assert!(syn.iter().all(|&s| s == 0.0));
            out.extend(fired.iter().map(|&k| k as u64 + 1000 * t as u64));
            out.extend(v.iter().chain(&u).chain(&trace).map(|x| x.to_bits()));
        }
        out
    }

    #[test]
    fn simd_and_portable_population_steps_agree_bit_for_bit() {
        assert_eq!(run(true), run(false));
    }
}
