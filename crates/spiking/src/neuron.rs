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

/// Advances a whole population by one step: `cur[k]` is neuron k's input;
/// `fired[k]` is set to 1 when it spiked, 0 otherwise. All slices have the
/// population's length.
pub(crate) fn step_population(
    v: &mut [f64],
    u: &mut [f64],
    cur: &[f64],
    fired: &mut [u8],
    p: &IzhikevichParams,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports the features the function enables.
            unsafe { step_avx512(v, u, cur, fired, p) };
            return;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports the features the function enables.
            unsafe { step_avx2(v, u, cur, fired, p) };
            return;
        }
    }
    step_generic(v, u, cur, fired, p);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn step_avx512(v: &mut [f64], u: &mut [f64], cur: &[f64], fired: &mut [u8], p: &IzhikevichParams) {
    step_generic(v, u, cur, fired, p)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn step_avx2(v: &mut [f64], u: &mut [f64], cur: &[f64], fired: &mut [u8], p: &IzhikevichParams) {
    step_generic(v, u, cur, fired, p)
}

#[inline(always)]
fn step_generic(v: &mut [f64], u: &mut [f64], cur: &[f64], fired: &mut [u8], p: &IzhikevichParams) {
    let n = v.len();
    let (u, cur, fired) = (&mut u[..n], &cur[..n], &mut fired[..n]);
    for k in 0..n {
        let f = canonical_step(&mut v[k], &mut u[k], cur[k], p);
        fired[k] = f as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_and_scalar_paths_agree() {
        let p = IzhikevichParams::REGULAR_SPIKING;
        let n = 37;
        let mut v1: Vec<f64> = (0..n).map(|k| -70.0 + k as f64).collect();
        let mut u1: Vec<f64> = v1.iter().map(|v| 0.2 * v).collect();
        let (mut v2, mut u2) = (v1.clone(), u1.clone());
        let mut f1 = vec![0u8; n];
        let mut f2 = vec![0u8; n];
        for t in 0..500 {
            let cur: Vec<f64> = (0..n).map(|k| ((k * 7 + t) % 23) as f64 - 3.0).collect();
            step_population(&mut v1, &mut u1, &cur, &mut f1, &p);
            for k in 0..n {
                f2[k] = canonical_step(&mut v2[k], &mut u2[k], cur[k], &p) as u8;
            }
            assert_eq!(f1, f2);
            assert!(v1.iter().zip(&v2).all(|(a, b)| a.to_bits() == b.to_bits()));
            assert!(u1.iter().zip(&u2).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }
}
