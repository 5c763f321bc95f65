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
//! # Gaussian transform: a vectorised ziggurat
//! Marsaglia and Tsang's ziggurat (2000) with 1024 layers of equal area
//! under `f(x) = exp(−x²/2)`, each lane drawing one 64-bit word per sample:
//! bits 0-9 pick the layer i, bit 10 the sign, bits 12-63 a uniform
//! `u ∈ [0, 1)` (52 bits). The candidate `x = u × X[i]` is accepted at once
//! when `u < X[i+1] / X[i]` (the point lies under the curve: 99.57 % of
//! draws); this fast path runs on all lanes at once with table gathers.
//! Lanes that miss it finish with scalar code drawing further words from
//! their own lane: the wedge test `F[i] + u'(F[i+1] − F[i]) < f(x)` (else a
//! fresh draw), or, in the base layer beyond `r = X[1] ≈ 4.0388`, Marsaglia's
//! exact tail method (`a = −ln(u₁)/r`, `b = −ln(u₂)`, accept when `2b > a²`,
//! return `r + a`). So the output is exactly N(0, 1) up to the 52-bit
//! resolution of the uniforms, with the full tail.
//!
//! The tables are computed once at start-up, the tail start `r` by
//! bisection so that the 1024 layers close at the mode, with this module's
//! own `exp` and `ln` (Taylor / atanh series on a reduced range, errors of
//! a few 1e-17) and IEEE square roots: only correctly rounded operations
//! (`+ − × ÷ sqrt`) and integer bit manipulation are used, never fused
//! multiply–add or the platform's libm, so the tables and the samples are
//! the same bits on every machine, and the scalar, AVX2 and AVX-512 builds
//! (chosen at run time with `is_x86_feature_detected!`) agree bit for bit.

/// Independent xoshiro256++ lanes per stream.
pub const LANES: usize = 8;
/// Normals produced per [`NormalStream::fill`] block (one per lane).
pub const BLOCK: usize = LANES;

/// [`LANES`] xoshiro256++ generators with a vectorised ziggurat.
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

/// [`fill_generic`] with AVX-512 intrinsics: the same operations (integer
/// xoshiro steps, table lookups, one multiply, one compare), so the same
/// bits; lanes that miss the fast test take the same scalar slow path.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
fn fill_avx512(st: &mut NormalStream, out: &mut [f64]) {
    use std::arch::x86_64::*;
    let t = tables();
    // SAFETY: the state words are arrays of 8 u64, the tables hold 257 and
    // 1024 f64 and the indices are < 1024, each chunk holds 8 f64.
    unsafe {
        let load = |w: &[u64; LANES]| _mm512_loadu_si512(w.as_ptr() as *const __m512i);
        let (mut s0, mut s1, mut s2, mut s3) = (
            load(&st.s[0]),
            load(&st.s[1]),
            load(&st.s[2]),
            load(&st.s[3]),
        );
        let byte = _mm512_set1_epi64(LAYER_MASK as i64);
        let one_bits = _mm512_set1_epi64(ONE_BITS as i64);
        let one = _mm512_set1_pd(1.0);
        let bit1 = _mm512_set1_epi64(1);
        for chunk in out.chunks_exact_mut(BLOCK) {
            let bits = _mm512_add_epi64(_mm512_rol_epi64::<23>(_mm512_add_epi64(s0, s3)), s0);
            let tt = _mm512_slli_epi64::<17>(s1);
            s2 = _mm512_xor_si512(s2, s0);
            s3 = _mm512_xor_si512(s3, s1);
            s1 = _mm512_xor_si512(s1, s2);
            s0 = _mm512_xor_si512(s0, s3);
            s2 = _mm512_xor_si512(s2, tt);
            s3 = _mm512_rol_epi64::<45>(s3);
            let i = _mm512_and_si512(bits, byte);
            let u = _mm512_sub_pd(
                _mm512_castsi512_pd(_mm512_or_si512(_mm512_srli_epi64::<12>(bits), one_bits)),
                one,
            );
            let xi = _mm512_i64gather_pd::<8>(i, t.x.as_ptr());
            let ri = _mm512_i64gather_pd::<8>(i, t.r.as_ptr());
            let x = _mm512_mul_pd(u, xi);
            let hit = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(u, ri);
            let sign = _mm512_slli_epi64::<63>(_mm512_and_si512(
                _mm512_srli_epi64::<SIGN_BIT>(bits),
                bit1,
            ));
            let z = _mm512_castsi512_pd(_mm512_or_si512(_mm512_castpd_si512(x), sign));
            _mm512_storeu_pd(chunk.as_mut_ptr(), z);
            if hit != 0xFF {
                let mut b = [0u64; LANES];
                _mm512_storeu_si512(b.as_mut_ptr() as *mut __m512i, bits);
                let store = |w: &mut [u64; LANES], v: __m512i| {
                    _mm512_storeu_si512(w.as_mut_ptr() as *mut __m512i, v)
                };
                store(&mut st.s[0], s0);
                store(&mut st.s[1], s1);
                store(&mut st.s[2], s2);
                store(&mut st.s[3], s3);
                for l in 0..LANES {
                    if hit & (1 << l) == 0 {
                        chunk[l] = st.slow(l, b[l], t);
                    }
                }
                (s0, s1, s2, s3) = (
                    load(&st.s[0]),
                    load(&st.s[1]),
                    load(&st.s[2]),
                    load(&st.s[3]),
                );
            }
        }
        let store = |w: &mut [u64; LANES], v: __m512i| {
            _mm512_storeu_si512(w.as_mut_ptr() as *mut __m512i, v)
        };
        store(&mut st.s[0], s0);
        store(&mut st.s[1], s1);
        store(&mut st.s[2], s2);
        store(&mut st.s[3], s3);
    }
}

/// [`fill_generic`] with AVX2 intrinsics (two halves of 4 lanes).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn fill_avx2(st: &mut NormalStream, out: &mut [f64]) {
    use std::arch::x86_64::*;
    let t = tables();
    // SAFETY: as in fill_avx512, with 4-lane halves of the 8-word arrays.
    unsafe {
        let ld = |w: &[u64; LANES], h: usize| {
            _mm256_loadu_si256(w.as_ptr().add(4 * h) as *const __m256i)
        };
        let mut s = [[_mm256_setzero_si256(); 2]; 4];
        for w in 0..4 {
            for h in 0..2 {
                s[w][h] = ld(&st.s[w], h);
            }
        }
        let byte = _mm256_set1_epi64x(LAYER_MASK as i64);
        let one_bits = _mm256_set1_epi64x(ONE_BITS as i64);
        let one = _mm256_set1_pd(1.0);
        let bit1 = _mm256_set1_epi64x(1);
        let rotl = |x: __m256i, k: i32| -> __m256i {
            // k is 23 or 45.
            if k == 23 {
                _mm256_or_si256(_mm256_slli_epi64::<23>(x), _mm256_srli_epi64::<41>(x))
            } else {
                _mm256_or_si256(_mm256_slli_epi64::<45>(x), _mm256_srli_epi64::<19>(x))
            }
        };
        for chunk in out.chunks_exact_mut(BLOCK) {
            let mut bits = [_mm256_setzero_si256(); 2];
            let mut hit = 0u32;
            for h in 0..2 {
                let [s0, s1, s2, s3] = [s[0][h], s[1][h], s[2][h], s[3][h]];
                let b = _mm256_add_epi64(rotl(_mm256_add_epi64(s0, s3), 23), s0);
                let tt = _mm256_slli_epi64::<17>(s1);
                let s2 = _mm256_xor_si256(s2, s0);
                let s3 = _mm256_xor_si256(s3, s1);
                let s1 = _mm256_xor_si256(s1, s2);
                let s0 = _mm256_xor_si256(s0, s3);
                let s2 = _mm256_xor_si256(s2, tt);
                let s3 = rotl(s3, 45);
                (s[0][h], s[1][h], s[2][h], s[3][h]) = (s0, s1, s2, s3);
                let i = _mm256_and_si256(b, byte);
                let u = _mm256_sub_pd(
                    _mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64::<12>(b), one_bits)),
                    one,
                );
                let xi = _mm256_i64gather_pd::<8>(t.x.as_ptr(), i);
                let ri = _mm256_i64gather_pd::<8>(t.r.as_ptr(), i);
                let x = _mm256_mul_pd(u, xi);
                hit |= (_mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(u, ri)) as u32) << (4 * h);
                let sign = _mm256_slli_epi64::<63>(_mm256_and_si256(
                    _mm256_srli_epi64::<{ SIGN_BIT as i32 }>(b),
                    bit1,
                ));
                let z = _mm256_castsi256_pd(_mm256_or_si256(_mm256_castpd_si256(x), sign));
                _mm256_storeu_pd(chunk.as_mut_ptr().add(4 * h), z);
                bits[h] = b;
            }
            if hit != 0xFF {
                let mut b = [0u64; LANES];
                for h in 0..2 {
                    _mm256_storeu_si256(b.as_mut_ptr().add(4 * h) as *mut __m256i, bits[h]);
                    for w in 0..4 {
                        _mm256_storeu_si256(
                            st.s[w].as_mut_ptr().add(4 * h) as *mut __m256i,
                            s[w][h],
                        );
                    }
                }
                for l in 0..LANES {
                    if hit & (1 << l) == 0 {
                        chunk[l] = st.slow(l, b[l], t);
                    }
                }
                for w in 0..4 {
                    for h in 0..2 {
                        s[w][h] = ld(&st.s[w], h);
                    }
                }
            }
        }
        for w in 0..4 {
            for h in 0..2 {
                _mm256_storeu_si256(st.s[w].as_mut_ptr().add(4 * h) as *mut __m256i, s[w][h]);
            }
        }
    }
}

#[inline(always)]
fn fill_generic(st: &mut NormalStream, out: &mut [f64]) {
    let t = tables();
    for chunk in out.chunks_exact_mut(BLOCK) {
        let bits = st.next_u64s();
        let mut z = [0.0f64; LANES];
        let mut miss = [false; LANES];
        for l in 0..LANES {
            let i = (bits[l] & LAYER_MASK) as usize;
            let u = f64::from_bits((bits[l] >> 12) | ONE_BITS) - 1.0;
            let x = u * t.x[i];
            miss[l] = u >= t.r[i]; // u is never NaN
            z[l] = f64::from_bits(x.to_bits() | ((bits[l] >> SIGN_BIT) & 1) << 63);
        }
        for l in 0..LANES {
            if miss[l] {
                z[l] = st.slow(l, bits[l], t);
            }
        }
        chunk.copy_from_slice(&z);
    }
}

impl NormalStream {
    /// Next output of one lane only.
    #[inline]
    fn next_lane(&mut self, l: usize) -> u64 {
        let [s0, s1, s2, s3] = &mut self.s;
        let r = s0[l]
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
        r
    }

    /// A uniform in (0, 1] from lane `l`.
    fn unit_open0(&mut self, l: usize) -> f64 {
        2.0 - f64::from_bits((self.next_lane(l) >> 12) | ONE_BITS)
    }

    /// The ziggurat's slow path for lane `l`, whose fast test failed on
    /// the word `bits`: wedge or tail, else fresh draws from the lane.
    #[cold]
    fn slow(&mut self, l: usize, mut bits: u64, t: &Tables) -> f64 {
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
                    let a = -ln_unit(self.unit_open0(l)) / r;
                    let b = -ln_unit(self.unit_open0(l));
                    if b + b > a * a {
                        return f64::from_bits((r + a).to_bits() | neg);
                    }
                }
            }
            // Wedge between layers i and i+1.
            let u2 = f64::from_bits((self.next_lane(l) >> 12) | ONE_BITS) - 1.0;
            if t.f[i] + u2 * (t.f[i + 1] - t.f[i]) < exp_neg_half_sq(x) {
                return f64::from_bits(x.to_bits() | neg);
            }
            bits = self.next_lane(l);
        }
    }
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

/// Ziggurat tables: `x[i]` the right edge of layer i (`x[0]` the base
/// layer's virtual width `v / f(r)`, `x[1] = r`, `x[256] = 0`), `r[i] =
/// x[i+1] / x[i]`, `f[i] = exp(−x[i]²/2)`.
#[derive(Debug)]
pub(crate) struct Tables {
    x: [f64; LAYERS + 1],
    r: [f64; LAYERS],
    f: [f64; LAYERS + 1],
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
    for i in 0..LAYERS {
        rr[i] = x[i + 1] / x[i];
    }
    (Tables { x, r: rr, f }, closure)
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
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut s = NormalStream::new(11, 2);
            // SAFETY: AVX2 is present.
            unsafe { fill_avx2(&mut s, &mut x) };
            assert!(bits(&x) == bits(&want) && s == portable, "AVX2");
        }
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
        {
            let mut s = NormalStream::new(11, 2);
            // SAFETY: AVX-512F/DQ are present.
            unsafe { fill_avx512(&mut s, &mut x) };
            assert!(bits(&x) == bits(&want) && s == portable, "AVX-512");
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
