//! Eight f64 lanes, three ways: portable arrays, AVX2 + FMA (two halves)
//! and AVX-512. Every operation is one IEEE operation per lane with the
//! same rounding in all three (no operation is fused unless it says so:
//! [`V8::fma`] is fused everywhere, `f64::mul_add` in the portable form),
//! so code written once over [`V8`] gives the same bits on every path.
//!
//! The AVX forms must only be used inside functions compiled with the
//! matching target features (callers check the CPU at run time, see
//! [`super::per_isa`]); the methods are `#[inline(always)]` so that they
//! inline into those.

#[cfg(target_arch = "x86_64")]
use super::u64x8::{AW2, AW5};
use super::u64x8::{PW8, W8};

/// Eight lanes of f64 and their masks.
pub(crate) trait V8: Copy {
    /// A mask of 8 lanes.
    type M: Copy;
    /// The integer lanes of the same instruction set.
    type W: W8;
    /// How many independent groups of 8 a kernel should interleave to
    /// overlap dependency chains without running out of registers.
    const CHAINS: usize;
    /// Loads 8 values.
    fn load(a: &[f64; 8]) -> Self;
    /// Stores 8 values.
    fn store(self, a: &mut [f64; 8]);
    /// All lanes `x`.
    fn splat(x: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    /// `|self|` (clears the sign bit).
    fn abs(self) -> Self;
    /// `self × b + c`, rounded once.
    fn fma(self, b: Self, c: Self) -> Self;
    /// `if x < lo { lo } else { x }` per lane.
    fn lower(lo: Self, x: Self) -> Self;
    /// `if x > hi { hi } else { x }` per lane.
    fn upper(hi: Self, x: Self) -> Self;
    /// `self ≥ o`.
    fn ge(self, o: Self) -> Self::M;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::M;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::M;
    /// `self ≤ o`.
    fn le(self, o: Self) -> Self::M;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::M;
    fn and(a: Self::M, b: Self::M) -> Self::M;
    fn any(m: Self::M) -> bool;
    /// The mask as bits: lane l at bit l.
    fn bits(m: Self::M) -> u8;
    /// `if m { a } else { b }` per lane.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
}

/// The portable form.
#[derive(Debug, Clone, Copy)]
pub(crate) struct P8(pub [f64; 8]);

impl P8 {
    #[inline(always)]
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = [0.0; 8];
        for l in 0..8 {
            r[l] = f(self.0[l], o.0[l]);
        }
        P8(r)
    }
    #[inline(always)]
    fn cmp(self, o: Self, f: impl Fn(f64, f64) -> bool) -> [bool; 8] {
        let mut r = [false; 8];
        for l in 0..8 {
            r[l] = f(self.0[l], o.0[l]);
        }
        r
    }
}

impl V8 for P8 {
    type M = [bool; 8];
    type W = PW8;
    // 8 lanes take 4 SSE2 registers: interleaving spills.
    const CHAINS: usize = 1;
    #[inline(always)]
    fn load(a: &[f64; 8]) -> Self {
        P8(*a)
    }
    #[inline(always)]
    fn store(self, a: &mut [f64; 8]) {
        *a = self.0;
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        P8([x; 8])
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.map2(o, |a, b| a + b)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.map2(o, |a, b| a - b)
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.map2(o, |a, b| a * b)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        P8(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn fma(self, b: Self, c: Self) -> Self {
        let mut r = [0.0; 8];
        for l in 0..8 {
            r[l] = self.0[l].mul_add(b.0[l], c.0[l]);
        }
        P8(r)
    }
    #[inline(always)]
    fn lower(lo: Self, x: Self) -> Self {
        x.map2(lo, |x, lo| if x < lo { lo } else { x })
    }
    #[inline(always)]
    fn upper(hi: Self, x: Self) -> Self {
        x.map2(hi, |x, hi| if x > hi { hi } else { x })
    }
    #[inline(always)]
    fn ge(self, o: Self) -> [bool; 8] {
        self.cmp(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> [bool; 8] {
        self.cmp(o, |a, b| a > b)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> [bool; 8] {
        self.cmp(o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> [bool; 8] {
        self.cmp(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> [bool; 8] {
        self.cmp(o, |a, b| a == b)
    }
    #[inline(always)]
    fn and(a: [bool; 8], b: [bool; 8]) -> [bool; 8] {
        let mut r = [false; 8];
        for l in 0..8 {
            r[l] = a[l] & b[l];
        }
        r
    }
    #[inline(always)]
    fn any(m: [bool; 8]) -> bool {
        m.iter().fold(false, |a, &b| a | b)
    }
    #[inline(always)]
    fn bits(m: [bool; 8]) -> u8 {
        let mut r = 0;
        for l in 0..8 {
            r |= (m[l] as u8) << l;
        }
        r
    }
    #[inline(always)]
    fn select(m: [bool; 8], a: Self, b: Self) -> Self {
        let mut r = [0.0; 8];
        for l in 0..8 {
            r[l] = if m[l] { a.0[l] } else { b.0[l] };
        }
        P8(r)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{A2, A5};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{AW2, AW5, V8};
    use std::arch::x86_64::*;

    /// AVX2 + FMA: two halves of 4 lanes.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct A2(__m256d, __m256d);

    // SAFETY (whole impl): only used in functions compiled with AVX2 and
    // FMA enabled, on CPUs that have them; loads and stores go through
    // arrays of 8 f64.
    impl V8 for A2 {
        type M = (__m256d, __m256d);
        type W = AW2;
        const CHAINS: usize = 2;
        #[inline(always)]
        fn load(a: &[f64; 8]) -> Self {
            unsafe {
                A2(
                    _mm256_loadu_pd(a.as_ptr()),
                    _mm256_loadu_pd(a.as_ptr().add(4)),
                )
            }
        }
        #[inline(always)]
        fn store(self, a: &mut [f64; 8]) {
            unsafe {
                _mm256_storeu_pd(a.as_mut_ptr(), self.0);
                _mm256_storeu_pd(a.as_mut_ptr().add(4), self.1);
            }
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { A2(_mm256_set1_pd(x), _mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            unsafe { A2(_mm256_add_pd(self.0, o.0), _mm256_add_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            unsafe { A2(_mm256_sub_pd(self.0, o.0), _mm256_sub_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            unsafe { A2(_mm256_mul_pd(self.0, o.0), _mm256_mul_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe {
                let sign = _mm256_set1_pd(-0.0);
                A2(
                    _mm256_andnot_pd(sign, self.0),
                    _mm256_andnot_pd(sign, self.1),
                )
            }
        }
        #[inline(always)]
        fn fma(self, b: Self, c: Self) -> Self {
            unsafe {
                A2(
                    _mm256_fmadd_pd(self.0, b.0, c.0),
                    _mm256_fmadd_pd(self.1, b.1, c.1),
                )
            }
        }
        #[inline(always)]
        fn lower(lo: Self, x: Self) -> Self {
            // max(a, b) = a > b ? a : b, i.e. lo when x < lo, else x.
            unsafe { A2(_mm256_max_pd(lo.0, x.0), _mm256_max_pd(lo.1, x.1)) }
        }
        #[inline(always)]
        fn upper(hi: Self, x: Self) -> Self {
            unsafe { A2(_mm256_min_pd(hi.0, x.0), _mm256_min_pd(hi.1, x.1)) }
        }
        #[inline(always)]
        fn ge(self, o: Self) -> Self::M {
            unsafe {
                (
                    _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, o.0),
                    _mm256_cmp_pd::<_CMP_GE_OQ>(self.1, o.1),
                )
            }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> Self::M {
            unsafe {
                (
                    _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0),
                    _mm256_cmp_pd::<_CMP_GT_OQ>(self.1, o.1),
                )
            }
        }
        #[inline(always)]
        fn lt(self, o: Self) -> Self::M {
            unsafe {
                (
                    _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0),
                    _mm256_cmp_pd::<_CMP_LT_OQ>(self.1, o.1),
                )
            }
        }
        #[inline(always)]
        fn le(self, o: Self) -> Self::M {
            unsafe {
                (
                    _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0),
                    _mm256_cmp_pd::<_CMP_LE_OQ>(self.1, o.1),
                )
            }
        }
        #[inline(always)]
        fn eq(self, o: Self) -> Self::M {
            unsafe {
                (
                    _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0),
                    _mm256_cmp_pd::<_CMP_EQ_OQ>(self.1, o.1),
                )
            }
        }
        #[inline(always)]
        fn and(a: Self::M, b: Self::M) -> Self::M {
            unsafe { (_mm256_and_pd(a.0, b.0), _mm256_and_pd(a.1, b.1)) }
        }
        #[inline(always)]
        fn any(m: Self::M) -> bool {
            unsafe { _mm256_movemask_pd(_mm256_or_pd(m.0, m.1)) != 0 }
        }
        #[inline(always)]
        fn bits(m: Self::M) -> u8 {
            unsafe { (_mm256_movemask_pd(m.0) | (_mm256_movemask_pd(m.1) << 4)) as u8 }
        }
        #[inline(always)]
        fn select(m: Self::M, a: Self, b: Self) -> Self {
            unsafe {
                A2(
                    _mm256_blendv_pd(b.0, a.0, m.0),
                    _mm256_blendv_pd(b.1, a.1, m.1),
                )
            }
        }
    }

    /// AVX-512: one register.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct A5(__m512d);

    // SAFETY (whole impl): only used in functions compiled with AVX-512F
    // enabled, on CPUs that have it; loads and stores go through arrays of
    // 8 f64.
    impl V8 for A5 {
        type M = __mmask8;
        type W = AW5;
        const CHAINS: usize = 2;
        #[inline(always)]
        fn load(a: &[f64; 8]) -> Self {
            unsafe { A5(_mm512_loadu_pd(a.as_ptr())) }
        }
        #[inline(always)]
        fn store(self, a: &mut [f64; 8]) {
            unsafe { _mm512_storeu_pd(a.as_mut_ptr(), self.0) }
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { A5(_mm512_set1_pd(x)) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            unsafe { A5(_mm512_add_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            unsafe { A5(_mm512_sub_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            unsafe { A5(_mm512_mul_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe { A5(_mm512_abs_pd(self.0)) }
        }
        #[inline(always)]
        fn fma(self, b: Self, c: Self) -> Self {
            unsafe { A5(_mm512_fmadd_pd(self.0, b.0, c.0)) }
        }
        #[inline(always)]
        fn lower(lo: Self, x: Self) -> Self {
            unsafe { A5(_mm512_max_pd(lo.0, x.0)) }
        }
        #[inline(always)]
        fn upper(hi: Self, x: Self) -> Self {
            unsafe { A5(_mm512_min_pd(hi.0, x.0)) }
        }
        #[inline(always)]
        fn ge(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_GE_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn lt(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn le(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn eq(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn and(a: __mmask8, b: __mmask8) -> __mmask8 {
            a & b
        }
        #[inline(always)]
        fn any(m: __mmask8) -> bool {
            m != 0
        }
        #[inline(always)]
        fn bits(m: __mmask8) -> u8 {
            m
        }
        #[inline(always)]
        fn select(m: __mmask8, a: Self, b: Self) -> Self {
            unsafe { A5(_mm512_mask_blend_pd(m, b.0, a.0)) }
        }
    }
}
