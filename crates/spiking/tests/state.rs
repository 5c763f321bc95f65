//! Saving and loading: bit-exact resume, clear errors for bad files.

use snn_nav_persist::{open, seal};
use snn_nav_spiking::probe::{benchmark_network, run_benchmark_protocol};
use snn_nav_spiking::{
    Engine, Learning, Network, NetworkConfig, NeuronId, Noise, STATE_KIND, STATE_VERSION,
    StateError,
};

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn assert_same(a: &Network, b: &Network) {
    assert_eq!(a.time_ms(), b.time_ms());
    assert_eq!(a.dopamine().to_bits(), b.dopamine().to_bits());
    for name in a.config().projections.keys() {
        let p = a.projection(name).unwrap();
        assert_eq!(bits(&a.weights(p).unwrap()), bits(&b.weights(p).unwrap()));
        assert_eq!(
            bits(&a.eligibility(p).unwrap()),
            bits(&b.eligibility(p).unwrap())
        );
    }
    for name in a.config().populations.keys() {
        let p = a.population(name).unwrap();
        let (va, ua) = a.membrane(p).unwrap();
        let (vb, ub) = b.membrane(p).unwrap();
        assert_eq!((bits(va), bits(ua)), (bits(vb), bits(ub)));
        assert_eq!(bits(&a.traces(p).unwrap()), bits(&b.traces(p).unwrap()));
    }
}

#[test]
fn save_load_continue_is_bit_identical_to_running_straight_through() {
    for engine in [Engine::Dense, Engine::Lazy] {
        let mut straight = benchmark_network(100, 200, 17, engine).unwrap();
        // Stop at an awkward moment: mid-window, pending synaptic input, a
        // forced spike queued, counts accumulated, learning rate changed.
        run_benchmark_protocol(&mut straight, 1_333);
        straight.set_learning(Learning::On { rate: 0.7 }).unwrap();
        let ml = straight.group("ML").unwrap();
        straight
            .set_group_noise(
                ml,
                Noise {
                    mean: 1.0,
                    std: 4.0,
                },
            )
            .unwrap();
        straight
            .force_spike(NeuronId {
                population: straight.population("motor").unwrap(),
                index: 7,
            })
            .unwrap();
        let bytes = straight.encode();
        let mut resumed = Network::decode(&bytes).unwrap();
        assert_eq!(resumed.engine(), engine);
        assert_eq!(resumed.encode(), bytes, "re-encoding is identical");
        assert_same(&straight, &resumed);
        for t in 0..3_000 {
            if (straight.time_ms() + t) % 1000 == 500 {
                straight.reward(-1.0).unwrap();
                resumed.reward(-1.0).unwrap();
            }
            assert_eq!(straight.step(), resumed.step(), "step {t} after loading");
        }
        assert_same(&straight, &resumed);
        assert_eq!(
            straight.take_group_spike_counts(),
            resumed.take_group_spike_counts()
        );
        assert_eq!(straight.encode(), resumed.encode());
    }
}

#[test]
fn sparse_frozen_state_round_trips() {
    let mut cfg = NetworkConfig::paper();
    cfg.projections
        .get_mut("sensory_to_motor")
        .unwrap()
        .connection_probability = 0.3;
    let mut net = Network::new(&cfg, 4).unwrap();
    net.set_learning(Learning::Frozen).unwrap();
    net.run(37);
    let back = Network::decode(&net.encode()).unwrap();
    let p = net.projection("sensory_to_motor").unwrap();
    assert_eq!(back.connections(p).unwrap(), net.connections(p).unwrap());
    assert_eq!(back.learning(), Learning::Frozen);
    assert_same(&net, &back);
}

#[test]
fn other_version_kind_or_shape_is_a_clear_error() {
    let net = Network::new(&NetworkConfig::paper(), 1).unwrap();
    let bytes = net.encode();
    let payload = open(&bytes, STATE_KIND, STATE_VERSION).unwrap();
    let newer = seal(STATE_KIND, STATE_VERSION + 1, payload);
    let err = Network::decode(&newer).unwrap_err();
    assert!(
        err.to_string()
            .contains(&format!("version {} is not supported", STATE_VERSION + 1)),
        "{err}"
    );
    // Version 1 (the lazy engine's earlier layout) is refused by name.
    assert_eq!(STATE_VERSION, 2);
    let v1 = seal(STATE_KIND, 1, payload);
    let err = Network::decode(&v1).unwrap_err();
    assert!(
        err.to_string().contains("version 1 is not supported"),
        "{err}"
    );
    let other = seal("snn-nav/results", STATE_VERSION, payload);
    let err = Network::decode(&other).unwrap_err();
    assert!(err.to_string().contains("results"), "{err}");
    let err = Network::decode_matching(&bytes, &NetworkConfig::scaled(100, 100)).unwrap_err();
    assert!(matches!(err, StateError::ShapeMismatch(_)));
    assert!(
        err.to_string()
            .contains("motor has 200 neurons in the state, 100 configured"),
        "{err}"
    );
    Network::decode_matching(&bytes, &NetworkConfig::paper()).unwrap();
}

fn states() -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for engine in [Engine::Dense, Engine::Lazy] {
        let mut net = benchmark_network(8, 12, 2, engine).unwrap();
        run_benchmark_protocol(&mut net, 777);
        out.push(net.encode());
    }
    let mut cfg = NetworkConfig::scaled(8, 6);
    cfg.projections
        .get_mut("sensory_to_motor")
        .unwrap()
        .connection_probability = 0.5;
    out.push(Network::new(&cfg, 3).unwrap().encode());
    out
}

#[test]
fn every_truncation_is_an_error() {
    for bytes in states() {
        for n in 0..bytes.len() {
            assert!(Network::decode(&bytes[..n]).is_err(), "prefix of {n} bytes");
        }
    }
}

#[test]
fn random_bytes_and_corrupted_payloads_never_panic() {
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    // Pure noise, with and without our magic in front.
    for len in [0usize, 1, 7, 8, 20, 64, 1000, 5000] {
        for _ in 0..50 {
            let mut b: Vec<u8> = (0..len).map(|_| next() as u8).collect();
            assert!(Network::decode(&b).is_err());
            if len >= 8 {
                b[..8].copy_from_slice(snn_nav_persist::MAGIC);
                assert!(Network::decode(&b).is_err());
            }
        }
    }
    // Flipped bits on the stored file: the checksum catches them.
    for bytes in states() {
        for _ in 0..300 {
            let mut b = bytes.clone();
            let k = next() as usize % b.len();
            b[k] ^= 1 << (next() % 8);
            assert!(Network::decode(&b).is_err());
        }
    }
    // Corrupted payloads behind a valid checksum (a buggy or hostile
    // writer): decode returns Ok or Err, never panics.
    let mut accepted = 0;
    for bytes in states() {
        let payload = open(&bytes, STATE_KIND, STATE_VERSION).unwrap().to_vec();
        for round in 0..3000 {
            let mut p = payload.clone();
            let flips = 1 + next() as usize % 4;
            for _ in 0..flips {
                let k = next() as usize % p.len();
                match round % 3 {
                    0 => p[k] ^= 1 << (next() % 8),
                    1 => p[k] = next() as u8,
                    _ => p[k] = 0xff,
                }
            }
            if round % 7 == 0 {
                let cut = next() as usize % p.len();
                p.truncate(cut);
            }
            if let Ok(mut net) = Network::decode(&seal(STATE_KIND, STATE_VERSION, &p)) {
                accepted += 1;
                net.run(20);
            }
        }
    }
    eprintln!("{accepted} corrupted payloads decoded to a usable network");
}

#[test]
fn state_is_saved_atomically_with_persist() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("brain.state");
    let mut net = benchmark_network(100, 200, 1, Engine::Lazy).unwrap();
    run_benchmark_protocol(&mut net, 600);
    snn_nav_persist::write_atomic(&path, &net.encode()).unwrap();
    let back = Network::decode(&std::fs::read(&path).unwrap()).unwrap();
    assert_same(&net, &back);
    let mut torn = std::fs::read(&path).unwrap();
    torn.truncate(torn.len() / 2);
    let err = Network::decode(&torn).unwrap_err();
    assert!(err.to_string().contains("truncated"), "{err}");
}
