//! The event-driven (lazy) synapse engine.
//!
//! # Scheme
//! A synapse (i, j) is brought up to date only when its presynaptic neuron
//! i fires (a *row touch*: the row's weights are needed then anyway, to be
//! delivered). A postsynaptic spike costs O(1), whatever the number of
//! presynaptic neurons: the LTP it causes is kept in per-column sums and
//! folded into each synapse at the next touch of its row. Everything is
//! expressed in a *window* of at most W weight updates (and a bounded
//! number of steps), after which every synapse is synchronised and the
//! window restarts.
//!
//! **Eligibility.** Between two spikes of pre neuron i (its row touches at
//! steps t_i and n), the trace i's post partners pair with is exactly
//! `x_i(τ) = X_i × td^(τ − t_i)` (`td` the trace decay, `X_i` the trace
//! just after i's spike: 1, or the old trace + 1 with additive traces),
//! i.e. `r_i × a_τ` with `r_i = X_i × td^(base − t_i)` per row and
//! `a_τ = td^(τ − base)` per step (`base` the window's first step). With
//! `D` the eligibility decay and k the number of updates done in the
//! window, a synapse's eligibility in *window units* `F = e × D^(−k)` only
//! changes by LTP between row touches, so
//!
//! ```text
//! F(k) = E_ij + A+ × r_i × (CA_j(k) − σA_ij),   CA_j = Σ_{post spikes τ of j} a_τ × D^(−k(τ))
//! ```
//!
//! with `E_ij` the synapse's F at its last touch and `σA_ij` the column sum
//! then (stored per synapse). A post spike adds one term to `CA_j` (and to
//! `CB_j = Σ a_τ D^(−k(τ)) G[k(τ)]`), nothing else.
//!
//! **Weight.** `G[k] = Σ_{l<k} inc_l D^l` (`inc_l = rate × DA_l`, 0 when
//! frozen) is the window's prefix sum, so that the update k adds
//! `(G[k+1] − G[k]) × F(k)` to the weight. Summing over the updates m..n
//! between two touches (m the touch's update index) gives the unclipped
//! change in closed form:
//!
//! ```text
//! T = E_ij (G[n] − G[m]) + A+ r_i (G[n] (CA_j − σA_ij) − (CB_j − σB_ij))
//! ```
//!
//! **Clipping, exactly.** Within a window the increments `inc` have one
//! sign (an update of the opposite sign restarts the window first) and `F`
//! is monotone between touches (LTP only, of the sign of `A+`), so the
//! unclipped path is unimodal: it first moves one way while `F` has the
//! sign of `E_ij`, then the other way once LTP has crossed zero. Clipping
//! at every update then equals, with `Q` the part of `T` after the
//! crossing and `inc, A+ ≥ 0` (the other sign combinations mirror it),
//! `w ← min(w_max, max(w_min, w + T − Q) + Q)`. When the crossing happened
//! in the column's last spike period K0 (or there was none), `Q = F ×
//! (G[n] − G[max(K0, m)])`: one multiply per synapse with per-column
//! `G[K0]`. A crossing in an earlier period (two or more post spikes in
//! the interval, the first of which already turned `F` around: rare, since
//! it needs a column to fire twice between two spikes of the row) is
//! detected per line of 8
//! synapses and that line is recomputed from the column's level at every
//! update of the interval (kept per window, one row of levels per update):
//! exact, just slower.
//!
//! **LTD and transmission** happen at the touch itself: `E ← F + A− ×
//! x_post_j × D^(−n)`, then `syn_j += gain × w`. Non-plastic projections
//! only deliver.
//!
//! **Windows of zero increments** (learning frozen, or no dopamine): a
//! window holds increments of one sign, and a zero increment after
//! nonzero ones restarts it, so in a window whose sign is still 0 every
//! `G[k]` is exactly 0: `T` and `Q` vanish and the clipping gives `w`
//! back, bit for bit. Its folds then compute only `F` (and a touch skips
//! the `dg0` scratch): the testing phase's synapse work is the eligibility
//! and the delivery. A test runs every randomised protocol with and
//! without this shortcut and compares all the bits.
//!
//! **Windows.** Every W updates (`D^(−W) ≤ 32`, at most 64), after at
//! most `L` steps (`td^(−L) ≤ 32`), when a column sum passes 256, and
//! before an update whose `inc` has the sign opposite to the window's,
//! every synapse is brought to the present (`w`, `E = flush(e)`, `σ = 0`)
//! and the sums restart from zero. Bounding the ranges of `D^(−k)`,
//! `r_i` and `CA` bounds the cancellation errors of the differences above
//! to a few hundred ulp of the terms. The result equals the dense
//! reference up to rounding (weights within ~1e-12; tests check 1e-10
//! over randomised protocols with weights pinned at their bounds).
//!
//! # Layout and kernels
//! Synapses are stored row-major in lines of 8 postsynaptic neurons,
//! `[w × 8, E × 8, σA × 8, σB × 8]` (256 bytes, 32 bytes per synapse), so
//! a row touch streams through contiguous memory; column sums and the
//! per-step vectors are contiguous arrays indexed by the postsynaptic
//! neuron. The kernels are written once, on arrays of 8 lanes, and
//! compiled for AVX-512, AVX2 + FMA and the portable baseline, chosen at
//! run time; they use fused multiply-adds (`f64::mul_add`, a libm call
//! where the hardware has none), so every path performs the same IEEE
//! operations and gives the same bits (tests check it).
//!
//! # Files
//! `state` holds the engine's arrays and window, `codec` their encoding,
//! `kernels` the per-line arithmetic above, `view` the loops over lines
//! and rows, and `engine` the steps (`SynapseEngine`) and their per-ISA
//! entry points.

mod codec;
mod engine;
mod kernels;
mod state;
mod view;

pub(crate) use state::LazyEngine;

/// Postsynaptic neurons per line.
pub(crate) const LANE: usize = 8;
/// f64 per line: `w`, `E`, `σA`, `σB`, `LANE` of each (256 bytes).
const LINE: usize = 4 * LANE;
/// Largest synchronisation window, in weight updates.
const MAX_WINDOW: usize = 64;
/// Largest window, in steps.
const MAX_WINDOW_MS: usize = 4096;
/// Largest factor `D^(−k)` or `td^(−(t − base))` a window may reach.
const RANGE: f64 = 32.0;
/// Spike periods remembered per column (the fast paths resolve a zero
/// crossing in any of them; older ones take the per-update path).
const RECORDS: usize = 4;
/// A column sum above this restarts the window at the next step.
const LEVEL_LIMIT: f64 = 256.0;

/// Rounds `n` up to a multiple of [`LANE`].
pub(crate) fn padded(n: usize) -> usize {
    n.div_ceil(LANE) * LANE
}

#[cfg(test)]
thread_local! {
    /// Test counters, per thread: lines that took the second stage, lines
    /// that took the per-update path, window restarts.
    pub(crate) static PATHS: std::cell::Cell<[u64; 3]> = const { std::cell::Cell::new([0; 3]) };
}

/// Counts a rare path for the tests (see [`PATHS`]).
#[cfg(test)]
fn count(path: usize) {
    PATHS.with(|p| {
        let mut v = p.get();
        v[path] += 1;
        p.set(v);
    });
}
