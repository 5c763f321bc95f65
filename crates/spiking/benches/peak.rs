//! This core's peak f64 multiply throughput: twelve independent chains of
//! 8-lane multiplies (AVX-512 where the CPU has it, else the compiler's
//! best vectors), so that neither latency nor memory limits them. The
//! network's kernels are compared with it (README, "Benchmarks"): criterion
//! reports the time of `OPS` vector multiplies.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

/// Vector multiplies per iteration (12 chains × 10,000 rounds).
const OPS: usize = 12 * 10_000;

#[inline(always)]
fn chains(m: f64) -> f64 {
    let mut a = [[1.0f64; 8]; 12];
    for _ in 0..OPS / 12 {
        for v in &mut a {
            for x in v.iter_mut() {
                *x *= m;
            }
        }
    }
    a.iter().flatten().sum()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn chains_avx512(m: f64) -> f64 {
    chains(m)
}

fn peak(c: &mut Criterion) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU supports the feature the function enables.
        c.bench_function("peak_f64x8_mul_120000", |b| {
            b.iter(|| unsafe { chains_avx512(black_box(0.999_999_9)) })
        });
        return;
    }
    c.bench_function("peak_f64x8_mul_120000", |b| {
        b.iter(|| chains(black_box(0.999_999_9)))
    });
}

criterion_group!(benches, peak);
criterion_main!(benches);
