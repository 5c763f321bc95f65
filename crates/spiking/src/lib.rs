//! Izhikevich populations and dopamine-modulated STDP: a pure, deterministic
//! spiking-network engine (no I/O, no threads, no clock; everything follows
//! from the configuration, the seed and the calls made).
//!
//! # Model
//! - **Neurons**: populations of Izhikevich (2003) neurons with
//!   per-population parameters (Table 1: a = 0.02, b = 0.2, c = −65, d = 8),
//!   integrated with the canonical scheme described in [`neuron`]: v in two
//!   0.5 ms half-steps, u once per 1 ms step with the new v, spike test
//!   `v ≥ 30` after the v update, then `v ← c`, `u ← u + d`.
//! - **Input current** of neuron k in a step: `drive_k + syn_k + noise_k`
//!   (summed in that order), where `drive` is set by the caller and held
//!   until changed ([`Network::set_group_current`],
//!   [`Network::set_neuron_currents`]), `syn` is the synaptic input from the
//!   previous step's presynaptic spikes (`gain × w` per spike), and `noise`
//!   is `mean + std × z`, `z ~ N(0, 1)` fresh every step ([`Network::set_noise`],
//!   [`Network::set_group_noise`]: motor babbling for training, unbiased
//!   background current for testing, switched at run time).
//! - **Learning**: the canonical DA-STDP rule of Table 2 (`shared/reference/
//!   da_stdp_single_synapse.json`): one trace per neuron, one eligibility per
//!   synapse, a global dopamine level, weights updated every
//!   `update_period_ms` steps.
//!
//! # The order of one 1 ms step (step t, `t = time_ms()` before it)
//! Between steps the caller may change inputs and call
//! [`Network::reward`]: `DA ← clamp(DA + r)` happens at once, so a reward
//! given before step t is the reference's "1. DA += r(t)". Then
//! [`Network::step`] does, in this order:
//!
//! 1. **currents**: `I = drive + syn + noise` for every neuron (the noise
//!    of a population is drawn only while one of its neurons has std ≠ 0);
//!    `syn` is then cleared;
//! 2. **neurons**: the canonical update of every neuron;
//! 3. **spikes**: neurons with `v ≥ 30` (and those forced with
//!    [`Network::force_spike`]) fire: `v ← c`, `u ← u + d`;
//! 4. **pairing**, with the traces as they stand (decayed to t, not yet
//!    including the spikes of t, so a pre and a post spike of the same step
//!    do not pair): for each post spike j, `e_ij += A+ × x_pre_i` (LTP) for
//!    every i; then for each pre spike i, `e_ij += A− × x_post_j` (LTD)
//!    for every j;
//! 5. **transmission**: each pre spike adds `gain × w_ij` to `syn_j`, for
//!    the next step (weights as they stand, before this step's update);
//! 6. **traces**: `x ← 1` for every neuron that fired (`trace_on_spike:
//!    set`, the reference) or `x ← x + 1` (`add`);
//! 7. **weights**, if `t % update_period_ms == 0`: `w ← clip(w + rate × DA ×
//!    e, w_min, w_max)` (skipped when [`Learning::Frozen`]), then `e ← e ×
//!    eligibility_decay` (also when frozen);
//! 8. **decays**: `x ← x × trace_decay_per_ms`, `DA ← DA × decay_per_ms`;
//! 9. spike counts per group and the raster are updated; `time_ms()`
//!    becomes t + 1. A spike of step t is stamped t + 1 ms in the raster.
//!
//! Steps 4, 6, 7, 8 are the reference's steps 2-5 in its order. Algorithm 1
//! of the paper lists the same operations with the membrane update after
//! the eligibility update; as a cycle this is the same sequence (spikes of
//! the previous membrane update → traces/eligibility → membrane → weights →
//! decays), except that Algorithm 1 updates the traces before pairing,
//! which would pair a neuron's spike with itself in the same step; we follow
//! the reference (pairing first). Tests check the order on one synapse
//! against the reference trajectory and on the whole network.
//!
//! # Flushing tiny values (subnormals)
//! Values that only decay (eligibility of a silent group, traces, dopamine)
//! would reach the subnormal range after ~70 s, where most CPUs take a slow
//! path for every arithmetic operation on them. After every decay a value below [`FLUSH_BELOW`] (2⁻⁷⁰) in
//! magnitude is set to exactly 0, in both engines. The effect is bounded:
//! a flushed eligibility could have moved its weight by at most
//! `rate × max|DA| × 2⁻⁷⁰ / (1 − 0.95) ≈ 1.7 × 10⁻²⁰` in all the future,
//! below half an ulp of every weight ≥ 2⁻⁹; the reference trajectories never
//! come near it (their smallest eligibility is 1.3 × 10⁻⁹).
//!
//! # Engines
//! [`Engine::Dense`] is the reference: every synapse at every update, the
//! canonical arithmetic exactly (a test checks it bit for bit against a
//! direct transcription of the reference's update order).
//! [`Engine::Lazy`] (the default) brings a synapse up to date only when its
//! presynaptic neuron fires; a postsynaptic spike costs O(1) (its LTP is
//! kept in per-column sums and folded in at the row's next touch, with
//! clipping kept exact: [`lazy`] documents the scheme). Weights and
//! eligibilities equal the dense engine's to ~1e-12 absolute (tests feed
//! both the same spikes for 20-30 s, and randomised protocols with weights
//! pinned at their bounds, tight bounds, sign flips of dopamine and
//! frozen spells to within 1e-10), and both pass the reference tests to
//! 1e-12. Whole networks give identical spike trains as long as the
//! dynamics do not amplify 1e-14 differences; the benchmark protocol does
//! (a one-ulp change of one drive current changes its spike train within
//! 2 s), so there the engines agree spike for spike for the first seconds
//! and statistically afterwards (`tests/engines.rs`). Frozen weights stay
//! bit-identical in both engines.
//!
//! The zero-sum normalisation (`plasticity.normalization: zero_sum`, see
//! [`Normalization`]) needs every synapse of a row at every update, which
//! the lazy scheme avoids by construction: only the dense engine implements
//! it, and [`Network::new`] picks the dense engine for such a network.
//!
//! # Noise
//! [`rng`] documents the generator: 8 interleaved xoshiro256++ lanes and a
//! vectorised 1024-layer ziggurat (exact tail and wedges, tables built with
//! the module's own exp/ln), bit-identical on every x86-64 path. Population p uses stream p of the
//! seed, so its noise does not depend on other populations.
//!
//! # Performance
//! `cargo bench -p snn-nav-spiking` runs the paper's network (100 → 200,
//! learning on) in the benchmark protocol of [`probe::benchmark_network`]
//! and its 10× and 100× scalings, with both engines; the `speed` example is
//! a quicker check. Single thread, no allocation in [`Network::step`],
//! memory 16 (dense) or 32 (lazy) bytes per synapse plus ~1 kB per
//! postsynaptic and ~100 bytes per other neuron. The hot loops
//! (population update, noise, row touches, full synchronisations) have
//! AVX-512, AVX2 and portable forms chosen at run time, bit-identical to
//! each other (`target-cpu=native` is never needed): the neuron update
//! never fuses a multiply and an add (the canonical arithmetic), the lazy
//! engine's kernels fuse them in every form (`f64::mul_add` in the
//! portable one). Vector data live in 64-byte aligned buffers.
//!
//! # State format (version 2)
//! [`Network::encode`] returns a [`snn_nav_persist::seal`] envelope of kind
//! [`STATE_KIND`] and version [`STATE_VERSION`] around this payload
//! (little endian; f64 as their IEEE bits, so the round trip is bit-exact):
//!
//! | field | encoding |
//! |---|---|
//! | configuration | u64 length + JSON of [`NetworkConfig`] |
//! | seed | u64 |
//! | engine | u8: 0 dense, 1 lazy |
//! | time (steps done) | u64 |
//! | dopamine | f64 |
//! | learning | u8 (0 frozen, 1 on) + f64 rate |
//! | spike-count window start, counts per group | u64, u64 × groups |
//! | per population (name order) | v, u, drive, pending synaptic input, noise mean, noise std, trace (before the end-of-step decay, which the engine applies at the start of the next step): f64 × n each; forced-spike flags u8 × n; noise generator: lanes 4 × 8 u64 (word-major), fix-up generator 4 u64 |
//! | per projection (name order) | u8 mask flag (+ u8 × pre·post when not all-to-all); engine state |
//! | dense engine state | w, e: f64 × pre·post each, row-major |
//! | lazy engine state | u64 window base (a step), u32 window position k, u8 window sign, u8 restart flag, f64 × (k+1) prefix sums G, f64 × (k+1)·padded(post) column levels per update, u32 row marks × pre, f64 row trace factors × pre, f64 column sums CA and CB × padded(post) each, u32 spike-period records × 4·padded(post) and f64 their jumps × 4·padded(post), f64 × pre·padded(post)·4: lines `[w×8, E×8, σA×8, σB×8]` of (pre i, posts 8b..8b+8) in the order (i, b); padded(n) = n rounded up to a multiple of 8 |
//!
//! Version 1 (the earlier lazy engine, whose synapses were synchronised
//! per column too) is refused with a [`StateError`] that names the version.
//! The raster is not part of the state. Decoding checks the envelope (kind,
//! version, length, CRC-32), every length, and every value's range, and
//! returns [`StateError`] (never panics). Files are written by the caller
//! with `snn_nav_persist::write_atomic`.

#![allow(clippy::needless_range_loop)] // explicit indices read best in numeric kernels

pub mod config;
pub mod engine;
mod error;
pub mod lazy;
mod network;
pub mod neuron;
mod observe;
pub mod probe;
pub mod rng;
mod simd;
mod state;

pub use config::{
    DopamineConfig, IzhikevichParams, NetworkConfig, Normalization, PlasticityConfig,
    PopulationConfig, ProjectionConfig, TraceMode,
};
pub use engine::{Engine, FLUSH_BELOW};
pub use error::{ConfigError, InputError, StateError};
pub use network::{Learning, MAX_CURRENT, Network, Noise, STATE_KIND, STATE_VERSION};
pub use observe::{
    GroupCount, GroupCounts, GroupId, GroupInfo, GroupWeight, NeuronId, PopulationId, ProjectionId,
    Raster, RasterSpike,
};
