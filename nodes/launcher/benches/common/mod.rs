//! What the launcher's benchmarks share: the shipped configs trimmed to a
//! training phase, and the median of repeated measurements.

use snn_nav_config::Configs;

/// The shipped configs with `sim_s` simulated seconds of training, no
/// testing episodes and no raster recording.
pub fn training_only(sim_s: f64) -> Configs {
    let overrides = [
        format!("launcher:protocol.train.sim_seconds:={sim_s}"),
        "launcher:protocol.test.episodes:=0".to_owned(),
        "launcher:protocol.record.raster_seconds:=0.0".to_owned(),
    ];
    Configs::load(&[], &overrides).expect("shipped configs")
}

/// (median, min, max) of the measurements.
pub fn median(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0], v[v.len() - 1])
}
