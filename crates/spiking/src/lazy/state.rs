//! The engine's state: the window and the per-row, per-column and
//! per-synapse arrays, and their construction.

use super::{LANE, LINE, MAX_WINDOW, MAX_WINDOW_MS, RANGE, RECORDS, padded};
use crate::engine::Rule;
use crate::simd::{AVec, Isa};

/// Powers `x^0, x^1, …` while `x^(−k) ≤ RANGE`, at most `max + 1` of them
/// (repeated products, so the same bits everywhere).
fn powers(x: f64, max: usize) -> Vec<f64> {
    let mut p = vec![1.0];
    while p.len() <= max {
        let next = p[p.len() - 1] * x;
        if 1.0 / next > RANGE {
            break;
        }
        p.push(next);
    }
    p
}

/// The window: its position, prefix sums and tables.
#[derive(Debug, Clone)]
pub(super) struct Window {
    /// Updates per window (W).
    pub(super) len: u32,
    /// Updates done in this window (k < W between calls).
    pub(super) k: u32,
    /// The step the window started at (`a_τ = td^(τ − base)`).
    pub(super) base: u64,
    /// Steps a window may span (`τ − base < len_ms`).
    pub(super) len_ms: u64,
    /// Sign of the nonzero increments of this window (0: none yet).
    pub(super) sign: i8,
    /// A column sum passed [`LEVEL_LIMIT`](super::LEVEL_LIMIT): restart at the next step.
    pub(super) restart: bool,
    /// `G[0..=k]`.
    pub(super) g: Vec<f64>,
    /// `D^k`, `k ≤ W`.
    pub(super) pw: Vec<f64>,
    /// `D^(−k)`.
    pub(super) pinv: Vec<f64>,
    /// `td^d`, `d ≤ len_ms`.
    pub(super) tpow: Vec<f64>,
    /// `td^(−d)`.
    pub(super) tinv: Vec<f64>,
    /// Row k (`npad` values): each column's sum `CA` when update k−1 was
    /// done, i.e. the level that update k−1 saw (row 0 is zero).
    pub(super) hist: AVec,
    /// Tests: never take the fold's shortcut for windows of zero
    /// increments (they compare it with the general fold bit for bit).
    #[cfg(test)]
    pub(super) general_fold: bool,
}

impl Window {
    /// Whether the folds take the zero-increment shortcut: only zero
    /// increments so far (`G ≡ 0`), unless a test turned it off.
    #[inline(always)]
    pub(super) fn still(&self) -> bool {
        #[cfg(test)]
        if self.general_fold {
            return false;
        }
        self.sign == 0
    }
}

/// See the module documentation.
#[derive(Debug, Clone)]
pub(crate) struct LazyEngine {
    pub(super) n_pre: usize,
    pub(super) n_post: usize,
    /// `padded(n_post)`.
    pub(super) npad: usize,
    /// Lines per row.
    pub(super) nb: usize,
    pub(super) rule: Rule,
    /// Line (i, b) at `(i × nb + b) × LINE`.
    pub(super) syn: AVec,
    /// 1.0 where a synapse exists, 0.0 elsewhere, at `i × npad + j`; `None`
    /// when all-to-all.
    pub(super) present: Option<AVec>,
    /// Presence of the lanes of a row's last line (all-to-all: 1 below
    /// `n_post`, 0 in the padding).
    pub(super) tail: [f64; LANE],
    /// Update index of each row's last touch.
    pub(super) row_m: Vec<u32>,
    /// `G[row_m]`.
    pub(super) row_g: Vec<f64>,
    /// The row trace factor `r_i`.
    pub(super) row_r: Vec<f64>,
    /// `CA_j` (padded).
    pub(super) col_a: AVec,
    /// `CB_j`.
    pub(super) col_b: AVec,
    /// The column's last [`RECORDS`] spike periods, newest first, at
    /// `r × npad + j`: update index K_r (0 when none in the window) ...
    pub(super) rec_k: Vec<u32>,
    /// ... `G[K_r]` ...
    pub(super) rec_g: AVec,
    /// ... and the jump of `CA_j` in that period.
    pub(super) rec_c: AVec,
    /// Per-step scratch: `A− × D^(−k) × x_post_j`.
    pub(super) lv: AVec,
    /// Per-step scratch: `G[k] − G[K0_j]`.
    pub(super) dg0: AVec,
    pub(super) win: Window,
    /// The highest instruction set the kernels may use (the best the CPU
    /// has unless a test lowers it).
    pub(super) isa: Isa,
}

impl LazyEngine {
    pub(crate) fn new(
        n_pre: usize,
        n_post: usize,
        rule: Rule,
        w_init: f64,
        exists: Option<&[bool]>,
    ) -> Self {
        let npad = padded(n_post);
        let nb = npad / LANE;
        let mut syn = AVec::zeros(n_pre * nb * LINE);
        let present = exists.map(|m| {
            let mut p = AVec::zeros(n_pre * npad);
            for i in 0..n_pre {
                for j in 0..n_post {
                    if m[i * n_post + j] {
                        p[i * npad + j] = 1.0;
                    }
                }
            }
            p
        });
        for i in 0..n_pre {
            for j in 0..n_post {
                if exists.is_none_or(|m| m[i * n_post + j]) {
                    syn[slot(nb, i, j)] = w_init;
                }
            }
        }
        let mut tail = [0.0; LANE];
        for (l, t) in tail.iter_mut().enumerate() {
            if (nb - 1) * LANE + l < n_post {
                *t = 1.0;
            }
        }
        let pw = powers(rule.decay, MAX_WINDOW);
        let len = pw.len() - 1;
        let tpow = powers(rule.trace_decay, MAX_WINDOW_MS);
        let len_ms = tpow.len() - 1;
        LazyEngine {
            n_pre,
            n_post,
            npad,
            nb,
            rule,
            syn,
            present,
            tail,
            row_m: vec![0; n_pre],
            row_g: vec![0.0; n_pre],
            row_r: vec![0.0; n_pre],
            col_a: AVec::zeros(npad),
            col_b: AVec::zeros(npad),
            rec_k: vec![0; RECORDS * npad],
            rec_g: AVec::zeros(RECORDS * npad),
            rec_c: AVec::zeros(RECORDS * npad),
            lv: AVec::zeros(npad),
            dg0: AVec::zeros(npad),
            win: Window {
                len: len.max(1) as u32,
                k: 0,
                base: 0,
                len_ms: len_ms.max(1) as u64,
                sign: 0,
                restart: false,
                g: vec![0.0; len.max(1) + 1],
                pinv: pw.iter().map(|p| 1.0 / p).collect(),
                pw,
                tinv: tpow.iter().map(|p| 1.0 / p).collect(),
                tpow,
                hist: AVec::zeros((len.max(1) + 1) * npad),
                #[cfg(test)]
                general_fold: false,
            },
            isa: Isa::BEST,
        }
    }

    /// Never takes the fold's zero-increment shortcut (tests compare the
    /// two bit for bit).
    #[cfg(test)]
    pub(crate) fn force_general_fold(&mut self) {
        self.win.general_fold = true;
    }

    /// Uses only the portable code paths (tests compare them with the
    /// SIMD ones bit for bit).
    #[cfg(test)]
    pub(crate) fn force_portable(&mut self) {
        self.isa = Isa::Portable;
    }

    /// Uses AVX2 at most (tests run the AVX2 kernels on AVX-512 machines).
    #[cfg(test)]
    pub(crate) fn force_avx2_at_most(&mut self) {
        #[cfg(target_arch = "x86_64")]
        {
            self.isa = self.isa.min(Isa::Avx2);
        }
    }
}

/// Index of w(i, j) in `syn` (E, σA, σB follow at strides of `LANE`).
#[inline(always)]
pub(super) fn slot(nb: usize, i: usize, j: usize) -> usize {
    (i * nb + j / LANE) * LINE + j % LANE
}
