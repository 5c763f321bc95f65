//! Eight u64 lanes, read also as sixteen u32 *slots* (slot 2l is the low
//! half of lane l, slot 2l + 1 its high half), three ways: portable
//! arrays, AVX2 (two halves) and AVX-512: the integer work of the noise
//! generator. Every operation is exact (integer arithmetic, table lookups,
//! one i32 → f64 conversion and one multiply per slot), so code written
//! once over [`W8`] gives the same bits on every path.
//!
//! Shift and rotation counts are arguments; every caller passes
//! constants, and after inlining the compiler emits the immediate forms.
//! As for [`super::V8`], the AVX forms must only be used inside functions
//! compiled with their target features.

/// Sixteen slot values, each below `N` (a power of two): made only by
/// [`W8::index`], which masks, so lookups in a table of `N` entries with
/// them never leave it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Index<W, const N: usize>(W);

/// Eight u64 lanes (sixteen u32 slots).
pub(crate) trait W8: Copy {
    /// Loads 8 lanes.
    fn load(a: &[u64; 8]) -> Self;
    /// Stores 8 lanes.
    fn store(self, a: &mut [u64; 8]);
    /// Lane-wise wrapping `self + o`.
    fn add(self, o: Self) -> Self;
    /// `self ^ o`.
    fn xor(self, o: Self) -> Self;
    /// Lane-wise `self << k`, `k < 64`.
    fn shl(self, k: u32) -> Self;
    /// Lane-wise rotation left by `k`, `0 < k < 64`.
    fn rotl(self, k: u32) -> Self;
    /// Slot-wise `self & m`.
    fn and32(self, m: u32) -> Self;
    /// Slot-wise logical `self >> k`, `k < 32`.
    fn shr32(self, k: u32) -> Self;
    /// Slot-wise, as i32: `−self` where the slot of `flags` has bit `bit`
    /// set, `self` elsewhere.
    fn negate_where(self, flags: Self, bit: u32) -> Self;
    /// Bit s set where slot s is below `table[idx_s]`, both read as i32.
    fn lt_lookup<const N: usize>(self, idx: Index<Self, N>, table: &[u32; N]) -> u16;
    /// `out[s] = (slot s as i32) as f64 × table[idx_s]`.
    fn scale_lookup<const N: usize>(
        self,
        idx: Index<Self, N>,
        table: &[f64; N],
        out: &mut [f64; 16],
    );

    /// The slots below `N`: `self & (N − 1)`.
    #[inline(always)]
    fn index<const N: usize>(self) -> Index<Self, N> {
        const { assert!(N.is_power_of_two() && N <= 1 << 31) };
        Index(self.and32(N as u32 - 1))
    }
}

/// The portable form.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PW8(pub [u64; 8]);

impl PW8 {
    #[inline(always)]
    fn map(self, f: impl Fn(u64) -> u64) -> Self {
        PW8(self.0.map(f))
    }
    #[inline(always)]
    fn map32(self, f: impl Fn(u32) -> u32) -> Self {
        self.map(|x| f(x as u32) as u64 | (f((x >> 32) as u32) as u64) << 32)
    }
    /// Slot s.
    #[inline(always)]
    fn slot(self, s: usize) -> u32 {
        (self.0[s / 2] >> (32 * (s % 2))) as u32
    }
}

impl W8 for PW8 {
    #[inline(always)]
    fn load(a: &[u64; 8]) -> Self {
        PW8(*a)
    }
    #[inline(always)]
    fn store(self, a: &mut [u64; 8]) {
        *a = self.0;
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let mut r = self.0;
        for l in 0..8 {
            r[l] = r[l].wrapping_add(o.0[l]);
        }
        PW8(r)
    }
    #[inline(always)]
    fn xor(self, o: Self) -> Self {
        let mut r = self.0;
        for l in 0..8 {
            r[l] ^= o.0[l];
        }
        PW8(r)
    }
    #[inline(always)]
    fn shl(self, k: u32) -> Self {
        self.map(|x| x << k)
    }
    #[inline(always)]
    fn rotl(self, k: u32) -> Self {
        self.map(|x| x.rotate_left(k))
    }
    #[inline(always)]
    fn and32(self, m: u32) -> Self {
        self.map32(|x| x & m)
    }
    #[inline(always)]
    fn shr32(self, k: u32) -> Self {
        self.map32(|x| x >> k)
    }
    #[inline(always)]
    fn negate_where(self, flags: Self, bit: u32) -> Self {
        let mut r = [0u64; 8];
        for s in 0..16 {
            let x = self.slot(s) as i32;
            let x = if flags.slot(s) & (1 << bit) != 0 {
                -x
            } else {
                x
            };
            r[s / 2] |= (x as u32 as u64) << (32 * (s % 2));
        }
        PW8(r)
    }
    #[inline(always)]
    fn lt_lookup<const N: usize>(self, idx: Index<Self, N>, table: &[u32; N]) -> u16 {
        let mut r = 0;
        for s in 0..16 {
            let below = (self.slot(s) as i32) < (table[idx.0.slot(s) as usize] as i32);
            r |= (below as u16) << s;
        }
        r
    }
    #[inline(always)]
    fn scale_lookup<const N: usize>(
        self,
        idx: Index<Self, N>,
        table: &[f64; N],
        out: &mut [f64; 16],
    ) {
        for s in 0..16 {
            out[s] = self.slot(s) as i32 as f64 * table[idx.0.slot(s) as usize];
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{AW2, AW5};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{Index, W8};
    use std::arch::x86_64::*;

    /// AVX2: two halves of 4 lanes (slots 0-7 and 8-15).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct AW2([__m256i; 2]);

    impl AW2 {
        #[inline(always)]
        fn map(self, f: impl Fn(__m256i) -> __m256i) -> Self {
            AW2([f(self.0[0]), f(self.0[1])])
        }
        #[inline(always)]
        fn map2(self, o: Self, f: impl Fn(__m256i, __m256i) -> __m256i) -> Self {
            AW2([f(self.0[0], o.0[0]), f(self.0[1], o.0[1])])
        }
    }

    // SAFETY (whole impl): only used in functions compiled with AVX2
    // enabled, on CPUs that have it; loads and stores go through arrays of
    // 8 u64 or 16 f64, and the gathers read `table[idx_s]` with every
    // `idx_s < N` (`Index`), inside the table.
    impl W8 for AW2 {
        #[inline(always)]
        fn load(a: &[u64; 8]) -> Self {
            let p = a.as_ptr() as *const __m256i;
            unsafe { AW2([_mm256_loadu_si256(p), _mm256_loadu_si256(p.add(1))]) }
        }
        #[inline(always)]
        fn store(self, a: &mut [u64; 8]) {
            let p = a.as_mut_ptr() as *mut __m256i;
            unsafe {
                _mm256_storeu_si256(p, self.0[0]);
                _mm256_storeu_si256(p.add(1), self.0[1]);
            }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            self.map2(o, |a, b| unsafe { _mm256_add_epi64(a, b) })
        }
        #[inline(always)]
        fn xor(self, o: Self) -> Self {
            self.map2(o, |a, b| unsafe { _mm256_xor_si256(a, b) })
        }
        #[inline(always)]
        fn shl(self, k: u32) -> Self {
            self.map(|a| unsafe { _mm256_sllv_epi64(a, _mm256_set1_epi64x(k as i64)) })
        }
        #[inline(always)]
        fn rotl(self, k: u32) -> Self {
            self.map(|a| unsafe {
                _mm256_or_si256(
                    _mm256_sllv_epi64(a, _mm256_set1_epi64x(k as i64)),
                    _mm256_srlv_epi64(a, _mm256_set1_epi64x(64 - k as i64)),
                )
            })
        }
        #[inline(always)]
        fn and32(self, m: u32) -> Self {
            self.map(|a| unsafe { _mm256_and_si256(a, _mm256_set1_epi32(m as i32)) })
        }
        #[inline(always)]
        fn shr32(self, k: u32) -> Self {
            self.map(|a| unsafe { _mm256_srlv_epi32(a, _mm256_set1_epi32(k as i32)) })
        }
        #[inline(always)]
        fn negate_where(self, flags: Self, bit: u32) -> Self {
            self.map2(flags, |x, f| unsafe {
                let b = _mm256_set1_epi32(1 << bit);
                let neg = _mm256_cmpeq_epi32(_mm256_and_si256(f, b), b);
                _mm256_sub_epi32(_mm256_xor_si256(x, neg), neg)
            })
        }
        #[inline(always)]
        fn lt_lookup<const N: usize>(self, idx: Index<Self, N>, table: &[u32; N]) -> u16 {
            let mut r = 0;
            for h in 0..2 {
                unsafe {
                    let t = _mm256_i32gather_epi32::<4>(table.as_ptr() as *const i32, idx.0.0[h]);
                    let lt = _mm256_cmpgt_epi32(t, self.0[h]);
                    r |= (_mm256_movemask_ps(_mm256_castsi256_ps(lt)) as u16) << (8 * h);
                }
            }
            r
        }
        #[inline(always)]
        fn scale_lookup<const N: usize>(
            self,
            idx: Index<Self, N>,
            table: &[f64; N],
            out: &mut [f64; 16],
        ) {
            for h in 0..2 {
                unsafe {
                    let (x, i) = (self.0[h], idx.0.0[h]);
                    let (x_lo, x_hi) =
                        (_mm256_castsi256_si128(x), _mm256_extracti128_si256::<1>(x));
                    let (i_lo, i_hi) =
                        (_mm256_castsi256_si128(i), _mm256_extracti128_si256::<1>(i));
                    let t_lo = _mm256_i32gather_pd::<8>(table.as_ptr(), i_lo);
                    let t_hi = _mm256_i32gather_pd::<8>(table.as_ptr(), i_hi);
                    let p = out.as_mut_ptr().add(8 * h);
                    _mm256_storeu_pd(p, _mm256_mul_pd(_mm256_cvtepi32_pd(x_lo), t_lo));
                    _mm256_storeu_pd(p.add(4), _mm256_mul_pd(_mm256_cvtepi32_pd(x_hi), t_hi));
                }
            }
        }
    }

    /// AVX-512: one register.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct AW5(__m512i);

    // SAFETY (whole impl): only used in functions compiled with AVX-512F
    // enabled, on CPUs that have it; otherwise as for `AW2`.
    impl W8 for AW5 {
        #[inline(always)]
        fn load(a: &[u64; 8]) -> Self {
            unsafe { AW5(_mm512_loadu_si512(a.as_ptr() as *const __m512i)) }
        }
        #[inline(always)]
        fn store(self, a: &mut [u64; 8]) {
            unsafe { _mm512_storeu_si512(a.as_mut_ptr() as *mut __m512i, self.0) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            unsafe { AW5(_mm512_add_epi64(self.0, o.0)) }
        }
        #[inline(always)]
        fn xor(self, o: Self) -> Self {
            unsafe { AW5(_mm512_xor_si512(self.0, o.0)) }
        }
        #[inline(always)]
        fn shl(self, k: u32) -> Self {
            unsafe { AW5(_mm512_sllv_epi64(self.0, _mm512_set1_epi64(k as i64))) }
        }
        #[inline(always)]
        fn rotl(self, k: u32) -> Self {
            unsafe { AW5(_mm512_rolv_epi64(self.0, _mm512_set1_epi64(k as i64))) }
        }
        #[inline(always)]
        fn and32(self, m: u32) -> Self {
            unsafe { AW5(_mm512_and_si512(self.0, _mm512_set1_epi32(m as i32))) }
        }
        #[inline(always)]
        fn shr32(self, k: u32) -> Self {
            unsafe { AW5(_mm512_srlv_epi32(self.0, _mm512_set1_epi32(k as i32))) }
        }
        #[inline(always)]
        fn negate_where(self, flags: Self, bit: u32) -> Self {
            unsafe {
                let neg = _mm512_test_epi32_mask(flags.0, _mm512_set1_epi32(1 << bit));
                AW5(_mm512_mask_sub_epi32(
                    self.0,
                    neg,
                    _mm512_setzero_si512(),
                    self.0,
                ))
            }
        }
        #[inline(always)]
        fn lt_lookup<const N: usize>(self, idx: Index<Self, N>, table: &[u32; N]) -> u16 {
            // Scalar loads rather than a gather: on the AMD cores this runs
            // on, a 16-element gather costs more than 16 loads.
            let mut ix = [0u32; 16];
            let mut t = [0u32; 16];
            unsafe {
                _mm512_storeu_si512(ix.as_mut_ptr() as *mut _, idx.0.0);
            }
            for s in 0..16 {
                t[s] = table[ix[s] as usize];
            }
            unsafe { _mm512_cmplt_epi32_mask(self.0, _mm512_loadu_si512(t.as_ptr() as *const _)) }
        }
        #[inline(always)]
        fn scale_lookup<const N: usize>(
            self,
            idx: Index<Self, N>,
            table: &[f64; N],
            out: &mut [f64; 16],
        ) {
            let mut ix = [0u32; 16];
            let mut t = [0f64; 16];
            unsafe {
                _mm512_storeu_si512(ix.as_mut_ptr() as *mut _, idx.0.0);
            }
            for s in 0..16 {
                t[s] = table[ix[s] as usize];
            }
            unsafe {
                let x = self.0;
                let (x_lo, x_hi) = (_mm512_castsi512_si256(x), _mm512_extracti64x4_epi64::<1>(x));
                let t_lo = _mm512_loadu_pd(t.as_ptr());
                let t_hi = _mm512_loadu_pd(t.as_ptr().add(8));
                let p = out.as_mut_ptr();
                _mm512_storeu_pd(p, _mm512_mul_pd(_mm512_cvtepi32_pd(x_lo), t_lo));
                _mm512_storeu_pd(p.add(8), _mm512_mul_pd(_mm512_cvtepi32_pd(x_hi), t_hi));
            }
        }
    }
}
