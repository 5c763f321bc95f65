//! Fast, exact-in-distribution Gaussian noise.
//!
//! # Generator
//! [`NormalStream`] runs [`LANES`] independent xoshiro256++ generators (the
//! algorithm of `rand_xoshiro::Xoshiro256PlusPlus`, written here in
//! structure-of-arrays form so the compiler vectorises the lanes), each
//! seeded with four consecutive outputs of SplitMix64 started from
//! `seed ⊕ (stream + 1) × 0x9E37_79B9_7F4A_7C15`, and the fix-up generator
//! with the next four. A test checks each against `rand_xoshiro`.
//!
//! # Gaussian transform: a vectorised ziggurat
//! Marsaglia and Tsang's ziggurat (2000) with 1024 layers of equal area
//! under `f(x) = exp(−x²/2)`. Each lane's 64-bit word gives two draws, its
//! low and high 32-bit halves ([`BLOCK`] = 16 normals per step of the 8
//! lanes, slot 2l and 2l+1 from lane l): bits 0-9 pick the layer i, bit
//! 10 the sign, bits 11-31 a uniform `u` of 21 bits. The candidate `x = ±u
//! × x[i] × 2⁻²¹` (an exact product in f64) is accepted at once when `u <
//! k[i] = ⌊(x[i+1] / x[i]) × 2²¹⌋ − 1`, an integer test that guarantees
//! `|x| < x[i+1]` (the point lies under the curve: 99.57 % of draws); this
//! fast path runs on all lanes at once with table gathers. Draws that miss
//! it finish in scalar code with further 64-bit words from a separate
//! *fix-up* generator (a ninth xoshiro256++ state, so that the lanes'
//! state stays in vector registers): the base layer's rectangle or
//! Marsaglia's exact tail method beyond `r = x[1] ≈ 4.0388` (`a =
//! −ln(u₁)/r`, `b = −ln(u₂)`, accept when `2b > a²`, return `r + a`), or
//! the wedge test `f[i] + u'(f[i+1] − f[i]) < f(x)` (decided by the
//! wedge's chord and tangent where they settle it, by the exponential
//! otherwise); a rejected draw is replaced by a fresh draw of the same
//! ziggurat on a whole 64-bit word (52-bit uniform) from the fix-up
//! generator, repeated until accepted. So the output is exactly N(0, 1) up
//! to the resolution of the uniforms (21 bits for the 99.6 % of draws that
//! take the fast path), with the full tail.
//!
//! The tables are computed once at start-up, the tail start `r` by
//! bisection so that the 1024 layers close at the mode, with this module's
//! own `exp` and `ln` (Taylor / atanh series on a reduced range, errors of
//! a few 1e-17) and IEEE square roots: only correctly rounded operations
//! (`+ − × ÷ sqrt`) and integer bit manipulation are used, never fused
//! multiply–add or the platform's libm, so the tables and the samples are
//! the same bits on every machine, and the scalar, AVX2 and AVX-512 builds
//! (chosen at run time with `is_x86_feature_detected!`) agree bit for bit:
//! the fast path is written once, over the integer lanes of
//! the crate's `simd` module.

use crate::simd::{Isa, PW8, V8, W8, per_isa};

/// Independent xoshiro256++ lanes per stream.
pub const LANES: usize = 8;
/// Normals produced per [`NormalStream::fill`] block (two per lane: one
/// from each 32-bit half of its 64-bit output).
pub const BLOCK: usize = 2 * LANES;

/// [`LANES`] xoshiro256++ generators with a vectorised ziggurat.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NormalStream {
    /// `s[w][lane]`: state word `w` of each lane.
    pub(crate) s: [[u64; LANES]; 4],
    /// The fix-up generator: further words for draws that miss the fast
    /// test (so that the lanes' state can stay in vector registers).
    pub(crate) fix: [u64; 4],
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
        let mut next_state = || loop {
            let words = [
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
            ];
            if words != [0; 4] {
                return words;
            }
        };
        let mut s = [[0u64; LANES]; 4];
        for lane in 0..LANES {
            for (w, word) in next_state().into_iter().enumerate() {
                s[w][lane] = word;
            }
        }
        let fix = next_state();
        NormalStream { s, fix }
    }

    /// Builds a stream from raw state words: `s[w][lane]` of the lanes and
    /// the fix-up generator's four words; `None` when a generator's state
    /// is all zero (xoshiro's one forbidden state).
    pub fn from_state(s: [[u64; LANES]; 4], fix: [u64; 4]) -> Option<NormalStream> {
        for lane in 0..LANES {
            if (0..4).all(|w| s[w][lane] == 0) {
                return None;
            }
        }
        if fix == [0; 4] {
            return None;
        }
        Some(NormalStream { s, fix })
    }

    /// The raw state words: `s[w][lane]` of the lanes, and the fix-up
    /// generator's.
    pub fn state(&self) -> ([[u64; LANES]; 4], [u64; 4]) {
        (self.s, self.fix)
    }

    /// Next output of every lane (xoshiro256++).
    #[inline(always)]
    pub fn next_u64s(&mut self) -> [u64; LANES] {
        let mut s = self.s.map(PW8);
        let r = xoshiro(&mut s);
        self.s = s.map(|w| w.0);
        r.0
    }

    /// Fills `out` with independent standard normals. `out.len()` must be a
    /// multiple of [`BLOCK`] (otherwise the tail is left untouched).
    pub fn fill(&mut self, out: &mut [f64]) {
        fill(self, out, Isa::BEST);
    }

    /// Like [`NormalStream::fill`] but always on the portable (baseline
    /// x86-64 / any target) code path; tests compare the two.
    pub fn fill_portable(&mut self, out: &mut [f64]) {
        fill(self, out, Isa::Portable);
    }
}

per_isa! {
    avx512 ["avx512f", "avx512dq"] avx2 ["avx2"]
    /// [`NormalStream::fill`] on the best instruction set the CPU has, at
    /// most `cap`.
    fn fill(st: &mut NormalStream, out: &mut [f64], cap: Isa) where at most cap;
    |V| { fill_lanes::<<V as V8>::W>(st, out) }
}

/// The generator's next 64-bit word in each lane (xoshiro256++), on the
/// state words `s[w]` of the 8 lanes.
#[inline(always)]
fn xoshiro<W: W8>(s: &mut [W; 4]) -> W {
    let [s0, s1, s2, s3] = *s;
    let r = s0.add(s3).rotl(23).add(s0);
    let t = s1.shl(17);
    let s2 = s2.xor(s0);
    let s3 = s3.xor(s1);
    let s1 = s1.xor(s2);
    let s0 = s0.xor(s3);
    let s2 = s2.xor(t);
    let s3 = s3.rotl(45);
    *s = [s0, s1, s2, s3];
    r
}

/// One 32-bit draw's fast candidate `±u × xs[i]` and whether it passes
/// the fast test (one slot of [`fill_lanes`], for the slow path).
#[inline(always)]
fn candidate(h: u32, t: &Tables) -> (f64, bool) {
    let i = (h & LAYER_MASK as u32) as usize;
    let u = (h >> U_SHIFT) as i32;
    let sv = if h & (1 << SIGN_BIT) != 0 { -u } else { u };
    (sv as f64 * t.xs[i], (u as u32) < t.k[i])
}

/// The slow path of a draw that missed the fast test, with further words
/// from the fix-up generator `f`.
#[cold]
#[inline(never)]
fn fix(f: &mut [u64; 4], h: u32, t: &Tables) -> f64 {
    Fix(f).slow32(h, t)
}

/// The fix-up generator, borrowed.
struct Fix<'a>(&'a mut [u64; 4]);

/// The 32-bit draw of slot `s` of a block from the lanes' words.
#[inline(always)]
fn half(words: &[u64; LANES], s: usize) -> u32 {
    (words[s / 2] >> (32 * (s % 2))) as u32
}

/// The blocks of `out`, on the lanes `W`: per block, the lanes' next words
/// (16 slots of 32 bits), each slot's layer, sign and uniform, the fast
/// test and the candidates with table lookups, all slots at once; slots
/// that miss the fast test then take the scalar slow path, in slot order.
#[inline(always)]
fn fill_lanes<W: W8>(st: &mut NormalStream, out: &mut [f64]) {
    let t = tables();
    let mut s = [
        W::load(&st.s[0]),
        W::load(&st.s[1]),
        W::load(&st.s[2]),
        W::load(&st.s[3]),
    ];
    let (blocks, _) = out.as_chunks_mut::<BLOCK>();
    for block in blocks {
        let bits = xoshiro(&mut s);
        let layer = bits.index::<LAYERS>();
        let u = bits.shr32(U_SHIFT);
        let fast = u.lt_lookup(layer, &t.k);
        u.negate_where(bits, SIGN_BIT)
            .scale_lookup(layer, &t.xs, block);
        if fast != 0xFFFF {
            let mut words = [0u64; LANES];
            bits.store(&mut words);
            for sl in 0..BLOCK {
                if fast & (1 << sl) == 0 {
                    block[sl] = fix(&mut st.fix, half(&words, sl), t);
                }
            }
        }
    }
    for (w, v) in st.s.iter_mut().zip(s) {
        v.store(w);
    }
}

impl Fix<'_> {
    /// Next output of the fix-up generator (xoshiro256++).
    #[inline]
    fn next_fix(&mut self) -> u64 {
        let [s0, s1, s2, s3] = &mut *self.0;
        let r = s0.wrapping_add(*s3).rotate_left(23).wrapping_add(*s0);
        let t = *s1 << 17;
        *s2 ^= *s0;
        *s3 ^= *s1;
        *s1 ^= *s2;
        *s0 ^= *s3;
        *s2 ^= t;
        *s3 = s3.rotate_left(45);
        r
    }

    /// A uniform in (0, 1] from lane `l`.
    fn unit_open0(&mut self) -> f64 {
        2.0 - f64::from_bits((self.next_fix() >> 12) | ONE_BITS)
    }

    /// The slow path of the 32-bit draw `h` of lane `l`, whose fast test
    /// failed: the base layer's rectangle or its tail, or the wedge test;
    /// when that rejects, a fresh 64-bit draw from the lane ([`Self::slow`]).
    #[cold]
    fn slow32(&mut self, h: u32, t: &Tables) -> f64 {
        let i = (h & LAYER_MASK as u32) as usize;
        let neg = ((h >> SIGN_BIT) as u64 & 1) << 63;
        let (x, _) = candidate(h, t);
        let ax = x.abs();
        if ax < t.x[i + 1] || (i == 0 && ax < t.x[1]) {
            // Under the curve (the fast test is conservative).
            return x;
        }
        if i == 0 {
            let r = t.x[1];
            loop {
                let a = -ln_unit(self.unit_open0()) / r;
                let b = -ln_unit(self.unit_open0());
                if b + b > a * a {
                    return f64::from_bits((r + a).to_bits() | neg);
                }
            }
        }
        let u2 = f64::from_bits((self.next_fix() >> 12) | ONE_BITS) - 1.0;
        if wedge_accepts(i, ax, t.f[i] + u2 * (t.f[i + 1] - t.f[i]), t) {
            return x;
        }
        let bits = self.next_fix();
        self.slow(bits, t)
    }

    /// A 64-bit ziggurat draw for lane `l` starting with the word `bits`
    /// (52-bit uniform): fast test, wedge or tail, else fresh draws from
    /// the lane.
    #[cold]
    fn slow(&mut self, mut bits: u64, t: &Tables) -> f64 {
        loop {
            let i = (bits & LAYER_MASK) as usize;
            let neg = ((bits >> SIGN_BIT) & 1) << 63;
            let u = f64::from_bits((bits >> 12) | ONE_BITS) - 1.0;
            let x = u * t.x[i];
            if u < t.r[i] {
                return f64::from_bits(x.to_bits() | neg);
            }
            if i == 0 {
                // Tail beyond r (Marsaglia 1964).
                let r = t.x[1];
                loop {
                    let a = -ln_unit(self.unit_open0()) / r;
                    let b = -ln_unit(self.unit_open0());
                    if b + b > a * a {
                        return f64::from_bits((r + a).to_bits() | neg);
                    }
                }
            }
            // Wedge between layers i and i+1.
            let u2 = f64::from_bits((self.next_fix() >> 12) | ONE_BITS) - 1.0;
            if wedge_accepts(i, x, t.f[i] + u2 * (t.f[i + 1] - t.f[i]), t) {
                return f64::from_bits(x.to_bits() | neg);
            }
            bits = self.next_fix();
        }
    }
}

/// The wedge test of layer i ≥ 1: whether the point (x, y), `x[i+1] ≤ x
/// ≤ x[i]` and `f[i] ≤ y ≤ f[i+1]`, lies under `exp(−x²/2)`. Where the
/// density is convex (x ≥ 1) it lies below the chord of the wedge and
/// above its tangent at `x[i]`; where it is concave (x ≤ 1) the other way
/// round: points clearly (by 1e-12, far beyond the rounding of these
/// lines) on the decided side of either line need no exponential.
#[inline]
fn wedge_accepts(i: usize, x: f64, y: f64, t: &Tables) -> bool {
    let (x0, x1) = (t.x[i + 1], t.x[i]);
    let (f0, f1) = (t.f[i + 1], t.f[i]);
    let margin = 1e-12 * f0;
    let chord = f1 + (f0 - f1) * ((x1 - x) / (x1 - x0));
    if x0 >= 1.0 {
        if y >= chord + margin {
            return false;
        }
        if y < f1 + x1 * f1 * (x1 - x) - margin {
            return true;
        }
    } else if x1 <= 1.0 {
        if y < chord - margin {
            return true;
        }
        if y >= f0 - x0 * f0 * (x - x0) + margin {
            return false;
        }
    }
    y < exp_neg_half_sq(x)
}

const ONE_BITS: u64 = 0x3FF0_0000_0000_0000;
const MANT: u64 = (1 << 52) - 1;
const TWO52: f64 = 4_503_599_627_370_496.0;
const TWO52_BITS: u64 = 0x4330_0000_0000_0000;

/// Layers of the ziggurat.
const LAYERS: usize = 1 << SIGN_BIT;
/// Bits of a word that pick the layer.
const LAYER_MASK: u64 = LAYERS as u64 - 1;
/// The bit of a word that gives the sign (the layer bits are below it).
const SIGN_BIT: u32 = 10;
/// The uniform of a 32-bit draw: its bits 11-31.
const U_SHIFT: u32 = 11;
/// 2²¹, the resolution of a 32-bit draw's uniform.
const U21: f64 = 2_097_152.0;

/// Ziggurat tables: `x[i]` the right edge of layer i (`x[0]` the base
/// layer's virtual width `v / f(r)`, `x[1] = r`, `x[256] = 0`), `r[i] =
/// x[i+1] / x[i]`, `f[i] = exp(−x[i]²/2)`.
#[derive(Debug)]
pub(crate) struct Tables {
    x: [f64; LAYERS + 1],
    r: [f64; LAYERS],
    f: [f64; LAYERS + 1],
    /// Fast test of a 32-bit draw: accept when its 21-bit uniform is below
    /// `k[i] = ⌊r[i] × 2²¹⌋ − 1` (conservative: then `|x| < x[i+1]`).
    k: [u32; LAYERS],
    /// `x[i] × 2⁻²¹`: the candidate of a 32-bit draw is `±u × xs[i]`.
    xs: [f64; LAYERS],
}

fn tables() -> &'static Tables {
    static T: std::sync::OnceLock<Tables> = std::sync::OnceLock::new();
    T.get_or_init(build_tables)
}

/// `∫_r^∞ exp(−x²/2) dx` by Laplace's continued fraction (r ≥ 2).
fn tail_area(r: f64) -> f64 {
    let mut cf = r;
    for k in (1..=300).rev() {
        cf = r + k as f64 / cf;
    }
    exp_neg_half_sq(r) / cf
}

/// The layers' edges for tail start `r`; returns the tables and the
/// closure error `f(x[N−1]) + v / x[N−1] − 1` (> 0: r too small).
fn layers(r: f64) -> (Tables, f64) {
    let fr = exp_neg_half_sq(r);
    let v = r * fr + tail_area(r);
    let mut x = [0.0; LAYERS + 1];
    let mut f = [0.0; LAYERS + 1];
    x[0] = v / fr;
    f[0] = 0.0;
    x[1] = r;
    f[1] = fr;
    let mut closure = 0.0;
    for i in 1..LAYERS {
        let next = f[i] + v / x[i];
        if i == LAYERS - 1 {
            closure = next - 1.0;
            break;
        }
        if next >= 1.0 {
            return (
                Tables {
                    x,
                    r: [0.0; LAYERS],
                    f,
                    k: [0; LAYERS],
                    xs: [0.0; LAYERS],
                },
                1.0,
            );
        }
        x[i + 1] = (-2.0 * ln_unit(next)).sqrt();
        f[i + 1] = next;
    }
    x[LAYERS] = 0.0;
    f[LAYERS] = 1.0;
    let mut rr = [0.0; LAYERS];
    let mut k = [0; LAYERS];
    let mut xs = [0.0; LAYERS];
    for i in 0..LAYERS {
        rr[i] = x[i + 1] / x[i];
        k[i] = ((rr[i] * U21) as u32).saturating_sub(1);
        xs[i] = x[i] / U21;
    }
    (Tables { x, r: rr, f, k, xs }, closure)
}

/// The tail start found by [`bisect_r`] (a test checks it is still what
/// the bisection gives), so that start-up does not pay the bisection.
const R_BITS: u64 = 0x4010_27c8_4109_fad6;

fn build_tables() -> Tables {
    layers(f64::from_bits(R_BITS)).0
}

#[cfg(test)]
/// The tail start r for which the layers close at the mode.
fn bisect_r() -> f64 {
    // Bisection on r: too small a tail start leaves area over at the top.
    let (mut lo, mut hi) = (3.0f64, 5.5f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if layers(mid).1 > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// `exp(−x²/2)` for finite x (0 below the smallest normal).
pub(crate) fn exp_neg_half_sq(x: f64) -> f64 {
    exp_small(-0.5 * (x * x))
}

/// `e^y` for y ≤ 0, correctly rounded operations only.
pub(crate) fn exp_small(y: f64) -> f64 {
    if y < -700.0 {
        return 0.0;
    }
    // y = k ln2 + t, |t| ≤ ln2/2; ln2 split so that k × LN2_HI is exact.
    const LN2_HI: f64 = 0.693_147_180_369_123_8; // 0x3FE6_2E42_FEE0_0000
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // Round to the nearest integer with the 1.5 × 2^52 trick (|y log2 e| < 2^51).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let kf = (y * std::f64::consts::LOG2_E + ROUND) - ROUND;
    let t = (y - kf * LN2_HI) - kf * LN2_LO;
    let mut p = 1.0 / 6_227_020_800.0; // 1/13!
    p = p * t + 1.0 / 479_001_600.0;
    p = p * t + 1.0 / 39_916_800.0;
    p = p * t + 1.0 / 3_628_800.0;
    p = p * t + 1.0 / 362_880.0;
    p = p * t + 1.0 / 40_320.0;
    p = p * t + 1.0 / 5_040.0;
    p = p * t + 1.0 / 720.0;
    p = p * t + 1.0 / 120.0;
    p = p * t + 1.0 / 24.0;
    p = p * t + 1.0 / 6.0;
    p = p * t + 0.5;
    p = p * t + 1.0;
    p = p * t + 1.0;
    let k = kf as i64; // in [-1010, 1]
    // 2^k in two steps so that subnormal results are handled.
    let h = k / 2;
    let two = |e: i64| f64::from_bits(((e + 1023) as u64) << 52);
    p * two(h) * two(k - h)
}

/// Natural logarithm of a positive normal `x`, correctly rounded
/// operations only.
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;
    use rand::SeedableRng;

    #[test]
    fn lanes_are_xoshiro256plusplus() {
        let mut st = NormalStream::new(42, 3);
        let (state, fix) = st.state();
        let from = |words: [u64; 4]| {
            let mut seed = [0u8; 32];
            for w in 0..4 {
                seed[w * 8..w * 8 + 8].copy_from_slice(&words[w].to_le_bytes());
            }
            rand_xoshiro::Xoshiro256PlusPlus::from_seed(seed)
        };
        let mut refs: Vec<rand_xoshiro::Xoshiro256PlusPlus> = (0..LANES)
            .map(|l| from([state[0][l], state[1][l], state[2][l], state[3][l]]))
            .collect();
        for _ in 0..1000 {
            let got = st.next_u64s();
            for l in 0..LANES {
                assert_eq!(got[l], refs[l].next_u64());
            }
        }
        let mut fix_ref = from(fix);
        for _ in 0..1000 {
            assert_eq!(Fix(&mut st.fix).next_fix(), fix_ref.next_u64());
        }
    }

    #[test]
    fn ln_exp_and_tables_are_accurate() {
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
        let mut we: f64 = 0.0;
        for k in 0..=20000 {
            let y = -(k as f64) * 0.0371;
            let want = y.exp();
            if want > 1e-300 {
                we = we.max((exp_small(y) - want).abs() / want);
            }
        }
        assert!(we < 4e-16, "exp relative error {we}");
        let t = tables();
        assert!(
            (t.x[1] - 4.038_849_846_109_505).abs() < 1e-12,
            "r = {}",
            t.x[1]
        );
        // Every layer has the same area.
        let v = t.x[1] * t.f[1] + tail_area(t.x[1]);
        for i in 1..LAYERS {
            let area = t.x[i] * (t.f[i + 1] - t.f[i]);
            // The top layer absorbs the bisection's closure residual.
            let tol = if i == LAYERS - 1 { 1e-10 } else { 1e-12 };
            assert!((area - v).abs() < tol * v, "layer {i}: {area} vs {v}");
        }
        assert_eq!(ln_unit(1.0), 0.0);
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn every_instruction_set_gives_the_same_bits() {
        let mut x = vec![0.0; BLOCK * 5000];
        let mut portable = NormalStream::new(11, 2);
        let mut want = x.clone();
        portable.fill_portable(&mut want);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        // (On a CPU without the features a form falls back to the next.)
        for isa in [Isa::Avx2, Isa::Avx512] {
            let mut s = NormalStream::new(11, 2);
            fill(&mut s, &mut x, isa);
            assert!(bits(&x) == bits(&want) && s == portable, "{isa:?}");
        }
    }

    #[test]
    fn stored_tail_start_is_the_bisection_result() {
        assert_eq!(R_BITS, bisect_r().to_bits());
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
#[cfg(test)]
mod wedgecheck {
    use super::*;
    #[test]
    fn quick_wedge_tests_agree_with_the_exponential() {
        let t = tables();
        let mut st = NormalStream::new(5, 0);
        let mut disagree = 0;
        for n in 0..2_000_000u64 {
            let w = st.next_u64s();
            let i = 1 + (w[0] % 1023) as usize;
            let u = (w[1] >> 11) as f64 / (1u64 << 53) as f64;
            let v = (w[2] >> 11) as f64 / (1u64 << 53) as f64;
            let x = t.x[i + 1] + u * (t.x[i] - t.x[i + 1]);
            let y = t.f[i] + v * (t.f[i + 1] - t.f[i]);
            if wedge_accepts(i, x, y, t) != (y < exp_neg_half_sq(x)) {
                disagree += 1;
            }
            let _ = n;
        }
        assert_eq!(disagree, 0);
    }
}
