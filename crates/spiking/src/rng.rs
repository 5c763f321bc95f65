//! Fast, exact-in-distribution Gaussian noise.
//!
//! # Generator
//! [`NormalStream`] runs [`LANES`] independent xoshiro256++ generators (the
//! algorithm of `rand_xoshiro::Xoshiro256PlusPlus`, written here in
//! structure-of-arrays form so the compiler vectorises the lanes), each
//! seeded with four consecutive outputs of SplitMix64 started from
//! `seed ⊕ (stream + 1) × 0x9E37_79B9_7F4A_7C15`. A test checks each lane
//! against `rand_xoshiro`.
//!
//! # Gaussian transform
//! Box–Muller on each lane, two normals per pair of 64-bit words `(a, b)`:
//! - `u1 = 2 − f64(1.m)` with the 52 high bits of `a` as mantissa, so
//!   `u1 ∈ {2⁻⁵², 2·2⁻⁵², …, 1}`; `r = sqrt(−2 ln u1)`. The largest
//!   |z| is therefore 8.49 (a tail mass of 2 × 10⁻¹⁷ is cut off).
//! - the angle is `θ = q·π/2 + φ` with the quadrant `q` from the top 2 bits
//!   of `b` and `φ ∈ [−π/4, π/4)` from the next 52 bits: uniform on a full
//!   turn. `sin φ`, `cos φ` are Taylor polynomials to φ¹⁵ / φ¹⁶ (truncation
//!   error below 5 × 10⁻¹⁷ on that interval); the quadrant rotation is a
//!   swap and sign flips (exact).
//! - `ln u1 = k ln 2 + ln m` with `m ∈ [√½, √2)`, `ln m = 2 atanh(s)`,
//!   `s = (m − 1)/(m + 1)`, the atanh series to s¹⁹ (truncation error below
//!   3 × 10⁻¹⁷ relative).
//!
//! Only IEEE-754 operations that are correctly rounded (`+ − × ÷ sqrt`) and
//! integer bit manipulation are used, never fused multiply–add, so the
//! scalar, AVX2 and AVX-512 builds (chosen at run time with
//! `is_x86_feature_detected!`) produce the same bits on every x86-64.

/// Independent xoshiro256++ lanes per stream.
pub const LANES: usize = 8;
/// Normals produced per [`NormalStream::fill`] block.
pub const BLOCK: usize = 2 * LANES;

/// [`LANES`] xoshiro256++ generators with a vectorised Box–Muller transform.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NormalStream {
    /// `s[w][lane]`: state word `w` of each lane.
    pub(crate) s: [[u64; LANES]; 4],
}

/// SplitMix64, used only to expand seeds.
pub(crate) fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl NormalStream {
    /// Stream number `stream` of the network seeded with `seed`.
    pub fn new(seed: u64, stream: u64) -> NormalStream {
        let mut sm = seed ^ stream.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let mut s = [[0u64; LANES]; 4];
        for lane in 0..LANES {
            loop {
                let words = [
                    splitmix64(&mut sm),
                    splitmix64(&mut sm),
                    splitmix64(&mut sm),
                    splitmix64(&mut sm),
                ];
                if words != [0; 4] {
                    for (w, word) in words.into_iter().enumerate() {
                        s[w][lane] = word;
                    }
                    break;
                }
            }
        }
        NormalStream { s }
    }

    /// Builds a stream from raw state words (`s[w][lane]`); `None` when a
    /// lane's state is all zero (xoshiro's one forbidden state).
    pub fn from_state(s: [[u64; LANES]; 4]) -> Option<NormalStream> {
        for lane in 0..LANES {
            if (0..4).all(|w| s[w][lane] == 0) {
                return None;
            }
        }
        Some(NormalStream { s })
    }

    /// The raw state words, `s[w][lane]`.
    pub fn state(&self) -> [[u64; LANES]; 4] {
        self.s
    }

    /// Next output of every lane (xoshiro256++).
    #[inline(always)]
    pub fn next_u64s(&mut self) -> [u64; LANES] {
        let mut r = [0u64; LANES];
        let [s0, s1, s2, s3] = &mut self.s;
        for l in 0..LANES {
            r[l] = s0[l]
                .wrapping_add(s3[l])
                .rotate_left(23)
                .wrapping_add(s0[l]);
            let t = s1[l] << 17;
            s2[l] ^= s0[l];
            s3[l] ^= s1[l];
            s1[l] ^= s2[l];
            s0[l] ^= s3[l];
            s2[l] ^= t;
            s3[l] = s3[l].rotate_left(45);
        }
        r
    }

    /// Fills `out` with independent standard normals. `out.len()` must be a
    /// multiple of [`BLOCK`] (otherwise the tail is left untouched).
    pub fn fill(&mut self, out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                // SAFETY: the CPU supports the features the function enables.
                unsafe { fill_avx512(self, out) };
                return;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports the features the function enables.
                unsafe { fill_avx2(self, out) };
                return;
            }
        }
        fill_generic(self, out);
    }

    /// Like [`NormalStream::fill`] but always on the portable (baseline
    /// x86-64 / any target) code path; tests compare the two.
    pub fn fill_portable(&mut self, out: &mut [f64]) {
        fill_generic(self, out);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
fn fill_avx512(s: &mut NormalStream, out: &mut [f64]) {
    fill_generic(s, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn fill_avx2(s: &mut NormalStream, out: &mut [f64]) {
    fill_generic(s, out)
}

#[inline(always)]
fn fill_generic(st: &mut NormalStream, out: &mut [f64]) {
    for chunk in out.chunks_exact_mut(BLOCK) {
        let a = st.next_u64s();
        let b = st.next_u64s();
        let (lo, hi) = chunk.split_at_mut(LANES);
        let lo: &mut [f64; LANES] = lo.try_into().expect("BLOCK = 2 LANES");
        let hi: &mut [f64; LANES] = hi.try_into().expect("BLOCK = 2 LANES");
        box_muller(&a, &b, lo, hi);
    }
}

const ONE_BITS: u64 = 0x3FF0_0000_0000_0000;
const MANT: u64 = (1 << 52) - 1;
const SIGN: u64 = 1 << 63;
const TWO52: f64 = 4_503_599_627_370_496.0;
const TWO52_BITS: u64 = 0x4330_0000_0000_0000;

#[inline(always)]
fn box_muller(a: &[u64; LANES], b: &[u64; LANES], z0: &mut [f64; LANES], z1: &mut [f64; LANES]) {
    for l in 0..LANES {
        // Radius.
        let y = f64::from_bits((a[l] >> 12) | ONE_BITS); // [1, 2)
        let u1 = 2.0 - y; // (0, 1], exact
        let r = (-2.0 * ln_unit(u1)).sqrt();
        // Angle.
        let q = b[l] >> 62;
        let f = f64::from_bits(((b[l] >> 10) & MANT) | ONE_BITS) - 1.5; // [-0.5, 0.5)
        let phi = f * std::f64::consts::FRAC_PI_2;
        let (s, c) = sincos_small(phi);
        let swap = (q & 1) == 1;
        let (x, yv) = if swap { (s, c) } else { (c, s) };
        let neg_x = ((q ^ (q >> 1)) & 1) << 63; // q = 1, 2
        let neg_y = (q >> 1) << 63; // q = 2, 3
        z0[l] = f64::from_bits((r * x).to_bits() ^ (neg_x & SIGN));
        z1[l] = f64::from_bits((r * yv).to_bits() ^ (neg_y & SIGN));
    }
}

/// Natural logarithm of a positive normal `x ≤ 1` (any positive normal in
/// fact), correctly rounded operations only.
#[inline(always)]
pub(crate) fn ln_unit(x: f64) -> f64 {
    let bits = x.to_bits();
    let e_bits = bits >> 52; // biased exponent (sign is 0)
    let m = f64::from_bits((bits & MANT) | ONE_BITS); // [1, 2)
    let big = m > std::f64::consts::SQRT_2;
    let m = if big { m * 0.5 } else { m };
    let k = f64::from_bits(TWO52_BITS | e_bits) - TWO52 - 1023.0 + if big { 1.0 } else { 0.0 };
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    // 2 atanh(s) = s (2 + s2 (2/3 + s2 (2/5 + ...)))
    let mut p = 2.0 / 19.0;
    p = p * s2 + 2.0 / 17.0;
    p = p * s2 + 2.0 / 15.0;
    p = p * s2 + 2.0 / 13.0;
    p = p * s2 + 2.0 / 11.0;
    p = p * s2 + 2.0 / 9.0;
    p = p * s2 + 2.0 / 7.0;
    p = p * s2 + 2.0 / 5.0;
    p = p * s2 + 2.0 / 3.0;
    let lnm = s * 2.0 + s * (s2 * p);
    k * std::f64::consts::LN_2 + lnm
}

/// `(sin φ, cos φ)` for `|φ| ≤ π/4`.
#[inline(always)]
pub(crate) fn sincos_small(phi: f64) -> (f64, f64) {
    let x2 = phi * phi;
    let mut s = -1.0 / 1_307_674_368_000.0; // -1/15!
    s = s * x2 + 1.0 / 6_227_020_800.0; // 1/13!
    s = s * x2 - 1.0 / 39_916_800.0; // 1/11!
    s = s * x2 + 1.0 / 362_880.0; // 1/9!
    s = s * x2 - 1.0 / 5_040.0; // 1/7!
    s = s * x2 + 1.0 / 120.0; // 1/5!
    s = s * x2 - 1.0 / 6.0; // 1/3!
    let sin = phi + phi * (x2 * s);
    let mut c = 1.0 / 20_922_789_888_000.0; // 1/16!
    c = c * x2 - 1.0 / 87_178_291_200.0; // 1/14!
    c = c * x2 + 1.0 / 479_001_600.0; // 1/12!
    c = c * x2 - 1.0 / 3_628_800.0; // 1/10!
    c = c * x2 + 1.0 / 40_320.0; // 1/8!
    c = c * x2 - 1.0 / 720.0; // 1/6!
    c = c * x2 + 1.0 / 24.0; // 1/4!
    c = c * x2 - 0.5;
    let cos = 1.0 + x2 * c;
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;
    use rand::SeedableRng;

    #[test]
    fn lanes_are_xoshiro256plusplus() {
        let mut st = NormalStream::new(42, 3);
        let state = st.state();
        let mut refs: Vec<rand_xoshiro::Xoshiro256PlusPlus> = (0..LANES)
            .map(|l| {
                let mut seed = [0u8; 32];
                for w in 0..4 {
                    seed[w * 8..w * 8 + 8].copy_from_slice(&state[w][l].to_le_bytes());
                }
                rand_xoshiro::Xoshiro256PlusPlus::from_seed(seed)
            })
            .collect();
        for _ in 0..1000 {
            let got = st.next_u64s();
            for l in 0..LANES {
                assert_eq!(got[l], refs[l].next_u64());
            }
        }
    }

    #[test]
    fn ln_and_sincos_are_accurate() {
        let mut worst: f64 = 0.0;
        let mut x = 1.0f64;
        while x > 1e-17 {
            for k in 0..200 {
                let v = x * (1.0 - k as f64 / 400.0);
                let got = ln_unit(v);
                let want = v.ln();
                let err = (got - want).abs() / want.abs().max(1e-300);
                if want != 0.0 {
                    worst = worst.max(err);
                }
            }
            x *= 0.37;
        }
        assert!(worst < 4e-16, "ln relative error {worst}");
        let mut ws: f64 = 0.0;
        let mut wc: f64 = 0.0;
        for k in -10000..=10000 {
            let phi = k as f64 / 10000.0 * std::f64::consts::FRAC_PI_4;
            let (s, c) = sincos_small(phi);
            ws = ws.max((s - phi.sin()).abs());
            wc = wc.max((c - phi.cos()).abs());
        }
        assert!(ws < 3e-16 && wc < 3e-16, "sin {ws} cos {wc}");
        assert_eq!(ln_unit(1.0), 0.0);
    }

    #[test]
    fn dispatched_and_portable_paths_agree_bit_for_bit() {
        let mut a = NormalStream::new(7, 0);
        let mut b = a.clone();
        let mut x = vec![0.0; BLOCK * 500];
        let mut y = vec![0.0; BLOCK * 500];
        a.fill(&mut x);
        b.fill_portable(&mut y);
        assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
        assert_eq!(a, b);
    }
}
