//! `snn-nav probe` reproduces the reference numbers of SPEC section 6.

use std::process::{Command, Output};

fn snn_nav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_snn-nav"))
        .args(args)
        .output()
        .expect("run snn-nav")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = snn_nav(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn reference(name: &str) -> serde_json::Value {
    // In-repo copies of `shared/reference/`.
    let path = format!(
        "{}/crates/spiking/tests/reference/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

fn u64s(v: &serde_json::Value) -> Vec<u64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect()
}

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn probe_neuron_gives_the_reference_spike_trains() {
    let r = reference("izhikevich_rs.json");
    for engine in ["lazy", "dense"] {
        let out = json(&[
            "probe",
            "neuron",
            "--current",
            "10",
            "--duration-ms",
            "1000",
            "--engine",
            engine,
            "--json",
        ]);
        assert_eq!(u64s(&out["spike_times_ms"]), u64s(&r["spike_times_ms_I10"]));
    }
    for (i, count) in r["spike_counts"].as_object().unwrap() {
        let out = json(&[
            "probe",
            "neuron",
            "--current",
            i,
            "--duration-ms",
            "1000",
            "--json",
        ]);
        let train = u64s(&out["spike_times_ms"]);
        assert_eq!(train.len() as u64, count.as_u64().unwrap(), "I = {i}");
        assert_eq!(
            train[0],
            r["first_spike_ms"][i].as_u64().unwrap(),
            "I = {i}"
        );
    }
    // Table 1 given explicitly gives the same train.
    let out = json(&[
        "probe",
        "neuron",
        "--current",
        "10",
        "--duration-ms",
        "1000",
        "--a",
        "0.02",
        "--b",
        "0.2",
        "--c",
        "-65",
        "--d",
        "8",
        "--json",
    ]);
    assert_eq!(u64s(&out["spike_times_ms"]), u64s(&r["spike_times_ms_I10"]));
}

#[test]
fn probe_synapse_gives_the_reference_trajectory() {
    let r = reference("da_stdp_single_synapse.json");
    for engine in ["lazy", "dense"] {
        let out = json(&[
            "probe",
            "synapse",
            "--pre-ms",
            "10",
            "--post-ms",
            "15",
            "--reward-ms",
            "500",
            "--duration-ms",
            "2000",
            "--engine",
            engine,
            "--json",
        ]);
        let t = u64s(&out["t_ms"]);
        assert_eq!(t, (0..=2000).collect::<Vec<u64>>());
        let times = u64s(&r["record_times_ms"]);
        for key in ["w", "eligibility", "dopamine"] {
            let got = f64s(&out[key]);
            assert_eq!(got.len(), 2001);
            for (k, want) in f64s(&r[key]).into_iter().enumerate() {
                let g = got[times[k] as usize];
                assert!(
                    (g - want).abs() <= 1e-12,
                    "{engine} {key}({}) {g} vs {want}",
                    times[k]
                );
            }
        }
        let w = f64s(&out["w"]);
        for (k, want) in f64s(&r["w_every_5ms_from_480_to_700"])
            .into_iter()
            .enumerate()
        {
            assert!((w[480 + 5 * k] - want).abs() <= 1e-12);
        }
        assert!((w[2000] - r["w_final"].as_f64().unwrap()).abs() <= 1e-12);
    }
}

#[test]
fn probe_synapse_punishment_and_human_output() {
    let out = json(&[
        "probe",
        "synapse",
        "--pre-ms",
        "10,40",
        "--post-ms",
        "15",
        "--reward-ms",
        "500",
        "--punish-ms",
        "700",
        "--duration-ms",
        "1000",
        "--json",
    ]);
    let da = f64s(&out["dopamine"]);
    assert!(da[699] > 0.0 && da[700] < 0.0, "punishment flips dopamine");
    let text = snn_nav(&[
        "probe",
        "synapse",
        "--pre-ms",
        "10",
        "--post-ms",
        "15",
        "--duration-ms",
        "300",
    ]);
    assert!(text.status.success());
    let s = String::from_utf8(text.stdout).unwrap();
    assert!(
        s.contains("t_ms") && s.contains("eligibility") && s.lines().count() == 6,
        "{s}"
    );
    let text = snn_nav(&[
        "probe",
        "neuron",
        "--current",
        "10",
        "--duration-ms",
        "1000",
    ]);
    let s = String::from_utf8(text.stdout).unwrap();
    assert!(s.contains("20 spikes") && s.contains("4 31 79"), "{s}");
}

#[test]
fn bad_arguments_fail_clearly() {
    for (args, needle) in [
        (
            vec!["probe", "neuron", "--current", "NaN", "--duration-ms", "10"],
            "finite",
        ),
        (
            vec!["probe", "neuron", "--current", "inf", "--duration-ms", "10"],
            "finite",
        ),
        (
            vec!["probe", "neuron", "--current", "5", "--duration-ms", "-10"],
            ">= 0",
        ),
        (
            vec!["probe", "neuron", "--current", "5", "--duration-ms", "1.5"],
            "whole number",
        ),
        (
            vec!["probe", "neuron", "--current", "1e9", "--duration-ms", "10"],
            "current",
        ),
        (vec!["probe", "neuron", "--current", "5"], "--duration-ms"),
        (
            vec![
                "probe",
                "synapse",
                "--pre-ms",
                "40,10",
                "--duration-ms",
                "100",
            ],
            "ascending",
        ),
        (
            vec![
                "probe",
                "synapse",
                "--pre-ms",
                "10,,40",
                "--duration-ms",
                "100",
            ],
            "empty",
        ),
        (
            vec![
                "probe",
                "synapse",
                "--post-ms",
                "1x",
                "--duration-ms",
                "100",
            ],
            "whole number",
        ),
        (
            vec!["probe", "synapse", "--pre-ms", "-5", "--duration-ms", "100"],
            "whole number",
        ),
        (
            vec![
                "probe",
                "synapse",
                "--pre-ms",
                "500",
                "--duration-ms",
                "100",
            ],
            "after the end",
        ),
        (vec!["probe", "synapse", "--duration-ms", "-1"], ">= 0"),
    ] {
        let out = snn_nav(&args);
        assert!(!out.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
