//! Vector lanes and run-time dispatch: [`V8`] (eight f64) and [`W8`]
//! (eight u64), each in a portable, an AVX2 and an AVX-512 form with the
//! same results bit for bit; [`per_isa`], which compiles a body written
//! once over them for each instruction set and runs the form the CPU
//! has; and [`AVec`], 64-byte aligned storage for them.

mod f64x8;
mod u64x8;

#[cfg(target_arch = "x86_64")]
pub(crate) use f64x8::{A2, A5};
pub(crate) use f64x8::{P8, V8};
pub(crate) use u64x8::{PW8, W8};

/// Which compiled form of a kernel runs (see [`per_isa`]). Ordered, so
/// that a cap can lower the choice (tests run every form).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Isa {
    /// The portable baseline ([`P8`]).
    Portable,
    /// AVX2 ([`A2`]).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX-512 ([`A5`]).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Isa {
    /// No cap: the best form the CPU has.
    #[cfg(target_arch = "x86_64")]
    pub(crate) const BEST: Isa = Isa::Avx512;
    /// No cap: the best form the CPU has.
    #[cfg(not(target_arch = "x86_64"))]
    pub(crate) const BEST: Isa = Isa::Portable;
}

/// Defines a function whose body is written once over the lane type `$V`
/// and compiled three times: with the AVX-512 features listed (`$V` =
/// [`A5`]), with the AVX2 features listed (`$V` = [`A2`]), and for the
/// portable baseline (`$V` = [`P8`]; `<$V as V8>::W` gives the integer
/// lanes of the same set). A call runs the first form whose features the
/// CPU has, tested with `is_x86_feature_detected!` on exactly the features
/// that form is compiled with (so its `unsafe` call is sound by
/// construction), and not above the cap `at most` when one is given.
///
/// ```text
/// per_isa! {
///     avx512 ["avx512f", "avx2", "fma"] avx2 ["avx2", "fma"]
///     /// Doc of the function.
///     fn restart(e: &mut LazyEngine, base: u64) where at most e.isa;
///     |V| { e.restart_inner::<V>(base) }
/// }
/// ```
///
/// The body must be `#[inline(always)]` code (generic over `$V` or not) so
/// that it is compiled inside each form; the generated forms themselves
/// are never inlined into callers without their features.
macro_rules! per_isa {
    (
        avx512 [$($f5:tt),+ $(,)?] avx2 [$($f2:tt),+ $(,)?]
        $(#[$attr:meta])*
        $vis:vis fn $name:ident $(<$(const $cn:ident: $ct:ty),+ $(,)?>)?
            ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)?
        $(where at most $cap:expr;)?
        |$V:ident| $body:block
    ) => {
        $(#[$attr])*
        $vis fn $name $(<$(const $cn: $ct),+>)? ($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                use $crate::simd::Isa;
                use ::std::arch::is_x86_feature_detected as has;
                // (Arguments that only steer the dispatch, such as a cap,
                // go unused in the forms.)
                $(#[target_feature(enable = $f5)])+
                #[allow(unused_variables)]
                fn avx512 $(<$(const $cn: $ct),+>)? ($($arg: $ty),*) $(-> $ret)? {
                    #[allow(dead_code)]
                    type $V = $crate::simd::A5;
                    $body
                }
                $(#[target_feature(enable = $f2)])+
                #[allow(unused_variables)]
                fn avx2 $(<$(const $cn: $ct),+>)? ($($arg: $ty),*) $(-> $ret)? {
                    #[allow(dead_code)]
                    type $V = $crate::simd::A2;
                    $body
                }
                let cap = Isa::BEST $(.min($cap))?;
                if cap >= Isa::Avx512 $(&& has!($f5))+ {
                    // SAFETY: the CPU has every feature `avx512` is
                    // compiled with (tested just above).
                    return unsafe { avx512 $(::<$($cn),+>)? ($($arg),*) };
                }
                if cap >= Isa::Avx2 $(&& has!($f2))+ {
                    // SAFETY: as above, for `avx2`.
                    return unsafe { avx2 $(::<$($cn),+>)? ($($arg),*) };
                }
            }
            // (Elsewhere only the portable form exists; the cap is read all
            // the same, so that nothing goes unused.)
            #[cfg(not(target_arch = "x86_64"))]
            {
                $(let _ = $cap;)?
            }
            #[allow(dead_code)]
            type $V = $crate::simd::P8;
            $body
        }
    };
}
pub(crate) use per_isa;

/// 8 f64 on a 64-byte boundary (one cache line, one AVX-512 register).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Block([f64; 8]);

/// A zero-initialised run of f64 that starts on a 64-byte boundary (so
/// that vector loads and stores of 8 never straddle two cache lines);
/// derefs to `[f64]` of exactly the requested length.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct AVec {
    blocks: Vec<Block>,
    len: usize,
}

impl AVec {
    /// `len` zeros.
    pub(crate) fn zeros(len: usize) -> AVec {
        AVec {
            blocks: vec![Block([0.0; 8]); len.div_ceil(8)],
            len,
        }
    }

    /// `len` copies of `x`.
    pub(crate) fn filled(len: usize, x: f64) -> AVec {
        let mut v = AVec::zeros(len);
        v.fill(x);
        v
    }
}

impl From<&[f64]> for AVec {
    fn from(s: &[f64]) -> AVec {
        let mut v = AVec::zeros(s.len());
        v.copy_from_slice(s);
        v
    }
}

impl std::ops::Deref for AVec {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        // SAFETY: `Block` is `repr(C)` around `[f64; 8]` with size 64 = its
        // alignment, so the blocks are one contiguous run of f64, of which
        // the first `len` (≤ 8 × blocks) are exposed.
        unsafe { std::slice::from_raw_parts(self.blocks.as_ptr() as *const f64, self.len) }
    }
}

impl std::ops::DerefMut for AVec {
    fn deref_mut(&mut self) -> &mut [f64] {
        // SAFETY: as in `deref`, and `&mut self` makes the borrow unique.
        unsafe { std::slice::from_raw_parts_mut(self.blocks.as_mut_ptr() as *mut f64, self.len) }
    }
}
