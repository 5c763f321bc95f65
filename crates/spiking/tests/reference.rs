//! The reference numbers of SPEC section 6, against both engines.

use snn_nav_spiking::probe::{SynapseProtocol, neuron_spike_train, synapse_trajectory};
use snn_nav_spiking::{Engine, IzhikevichParams};

const ENGINES: [Engine; 2] = [Engine::Dense, Engine::Lazy];

fn reference(name: &str) -> serde_json::Value {
    // In-repo copies of `shared/reference/` (see tests/reference/README.md).
    let path = format!("{}/tests/reference/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn izhikevich_reference_spike_trains() {
    let r = reference("izhikevich_rs.json");
    let want: Vec<u64> = r["spike_times_ms_I10"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    for engine in ENGINES {
        let rs = IzhikevichParams::REGULAR_SPIKING;
        let got = neuron_spike_train(rs, -65.0, 10.0, 1000, engine).unwrap();
        assert_eq!(got, want, "I = 10, {engine:?}");
        for (i, count) in r["spike_counts"].as_object().unwrap() {
            let current: f64 = i.parse().unwrap();
            let train = neuron_spike_train(rs, -65.0, current, 1000, engine).unwrap();
            assert_eq!(
                train.len() as u64,
                count.as_u64().unwrap(),
                "count, I = {i}"
            );
            let first = r["first_spike_ms"][i].as_u64().unwrap();
            assert_eq!(train[0], first, "first spike, I = {i}");
        }
    }
}

#[test]
fn da_stdp_reference_trajectory() {
    let r = reference("da_stdp_single_synapse.json");
    let pre = r["pre_spike_ms"].as_u64().unwrap();
    let post = r["post_spike_ms"].as_u64().unwrap();
    let mut p = SynapseProtocol::table_2(vec![pre], vec![post], 2000);
    p.reward_ms = r["reward"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.parse().unwrap())
        .collect();
    let times: Vec<usize> = r["record_times_ms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect();
    for engine in ENGINES {
        let tr = synapse_trajectory(&p, engine).unwrap();
        assert_eq!(tr.t_ms.len(), 2001);
        for (key, series) in [
            ("w", &tr.w),
            ("eligibility", &tr.eligibility),
            ("dopamine", &tr.dopamine),
        ] {
            for (k, want) in floats(&r[key]).into_iter().enumerate() {
                let got = series[times[k]];
                assert!(
                    (got - want).abs() <= 1e-12,
                    "{engine:?} {key}({}) = {got}, reference {want}",
                    times[k]
                );
            }
        }
        for (k, want) in floats(&r["w_every_5ms_from_480_to_700"])
            .into_iter()
            .enumerate()
        {
            let t = 480 + 5 * k;
            assert!(
                (tr.w[t] - want).abs() <= 1e-12,
                "{engine:?} w({t}) = {}, {want}",
                tr.w[t]
            );
        }
        let wf = r["w_final"].as_f64().unwrap();
        assert!((tr.w[2000] - wf).abs() <= 1e-12);
    }
}

#[test]
fn da_stdp_dense_matches_a_direct_transcription_bit_for_bit() {
    // The reference's update order written out for one synapse; the dense
    // engine must give the very same bits.
    let (pre, post, reward) = (10u64, 15u64, 500u64);
    let (mut w, mut e, mut da, mut xp, mut xq) = (1.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut want = Vec::new();
    for t in 0..=2000u64 {
        if t == reward {
            da += 1.0;
        }
        if t == post {
            e += 1.0 * xp;
        }
        if t == pre {
            e += -1.1 * xq;
        }
        if t == pre {
            xp = 1.0;
        }
        if t == post {
            xq = 1.0;
        }
        if t % 5 == 0 {
            w = (w + da * e).clamp(0.0, 4.0);
            e *= 0.95;
        }
        xp *= 0.99;
        xq *= 0.99;
        da *= 0.995;
        want.push((w, e, da));
    }
    let mut p = SynapseProtocol::table_2(vec![pre], vec![post], 2000);
    p.reward_ms = vec![reward];
    let tr = synapse_trajectory(&p, Engine::Dense).unwrap();
    for (t, &(w, e, da)) in want.iter().enumerate() {
        assert_eq!(tr.w[t].to_bits(), w.to_bits(), "w({t})");
        assert_eq!(tr.eligibility[t].to_bits(), e.to_bits(), "e({t})");
        assert_eq!(tr.dopamine[t].to_bits(), da.to_bits(), "da({t})");
    }
}
