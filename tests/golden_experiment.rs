//! The shipped experiment, shortened, gives the same JSON bit for bit as the
//! file committed before the configuration and wire-layer redesign
//! (`tests/golden/experiment_short.json`): restructuring must not move a
//! single result. serde_json writes every f64 so that it reads back to the
//! same bits, so equal text means equal numbers.
//!
//! Regenerated once since, when the brain began to limit its own commands
//! to the robot's (`decoding.limits`): the same uniform scaling the
//! simulator applied before, now done on the twist instead of the wheel
//! speeds, so it moved one path length by 9e-16 m and nothing else.
//!
//! The file was written by
//!
//! ```text
//! snn-nav experiment --json -p launcher:protocol.train.sim_seconds:=150.0 \
//!     -p launcher:protocol.test.episodes:=6 -p launcher:protocol.record.raster_seconds:=0.5
//! ```
//!
//! Regenerate it only for a change that is meant to change results, and say
//! so in the commit.

use std::process::Command;

const ARGS: [&str; 8] = [
    "experiment",
    "--json",
    "-p",
    "launcher:protocol.train.sim_seconds:=150.0",
    "-p",
    "launcher:protocol.test.episodes:=6",
    "-p",
    "launcher:protocol.record.raster_seconds:=0.5",
];

#[test]
fn short_experiment_matches_the_golden_file_bit_for_bit() {
    let out = Command::new(env!("CARGO_BIN_EXE_snn-nav"))
        .args(ARGS)
        .output()
        .expect("run snn-nav");
    assert!(
        out.status.success(),
        "snn-nav {ARGS:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/experiment_short.json"
    );
    let golden = std::fs::read_to_string(path).expect("golden file");
    let got: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let want: serde_json::Value = serde_json::from_str(&golden).expect("golden JSON");
    // Compare the values first, so a mismatch names where it is.
    if got != want {
        for phase in ["train", "test"] {
            for key in want[phase]
                .as_object()
                .map(|o| o.keys().cloned().collect::<Vec<_>>())
                .unwrap_or_default()
            {
                assert_eq!(
                    got[phase][&key], want[phase][&key],
                    "{phase}.{key} differs from {path}"
                );
            }
        }
        panic!("output differs from {path}");
    }
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim_end(),
        golden.trim_end(),
        "same values, different text"
    );
}
