//! The in-process commands of the `snn-nav` command line, over the pure
//! libraries (no DDS):
//!
//! | module | command |
//! |---|---|
//! | [`experiment`] | `snn-nav experiment`: train and test in-process, resumable |
//! | [`sweep`] | `snn-nav sweep`: many training seeds in parallel, mean and 95 % CI; grids of settings, shards and their merge |
//! | [`transfer`] | `snn-nav transfer`: train on one robot profile, test on another (frozen, fine-tuned, from scratch, Braitenberg) |
//! | [`figures`] | `snn-nav figures`: the figures from a results JSON |
//! | [`probe`] | `snn-nav probe`: a neuron's spike train, a synapse's trajectory |
//! | [`params`] | `snn-nav params`: every node's declared parameters as tables, Markdown or a parameter file |
//! | [`report`] | the results table, JSON and CSV (also used by `snn-nav run`) |

pub mod experiment;
pub mod figures;
pub mod params;
pub mod probe;
pub mod report;
pub mod sweep;
pub mod transfer;
