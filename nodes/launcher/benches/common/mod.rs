//! What the launcher's benchmarks share: the shipped configs trimmed to a
//! training phase or whole, and the median of repeated measurements.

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

/// The shipped configs as they are (training and testing), without the
/// raster recording: the bench's "whole shipped experiment".
// Each bench compiles this module on its own; only realtime_factor (and
// examples/lockstep_profile) use this one.
#[allow(dead_code)]
pub fn whole_shipped() -> Configs {
    Configs::load(
        &[],
        &["launcher:protocol.record.raster_seconds:=0.0".to_owned()],
    )
    .expect("shipped configs")
}

/// (median, min, max) of the measurements.
pub fn median(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0], v[v.len() - 1])
}
