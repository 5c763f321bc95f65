//! The network as the brain uses it: configuration, inputs, the learning
//! rule's sign logic, frozen mode, observation and bad input.

use snn_nav_spiking::probe::{benchmark_network, run_benchmark_protocol};
use snn_nav_spiking::{Engine, InputError, Learning, Network, NetworkConfig, NeuronId, Noise};

const ENGINES: [Engine; 2] = [Engine::Dense, Engine::Lazy];

fn brain_yaml() -> NetworkConfig {
    let path = format!("{}/../../config/brain.yaml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let doc: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).unwrap();
    let net = doc["brain"]["ros__parameters"]["network"].clone();
    serde_yaml_ng::from_value(net).unwrap()
}

/// `config/brain.yaml` holds the paper's network (Tables 1-3). The synaptic
/// gain and the learning rate are not in the paper's tables (it only says
/// that the "coefficients governing neuronal currents" were tuned), so they
/// are the project's own tuned values and are compared apart from the rest.
#[test]
fn brain_yaml_is_the_papers_network() {
    let cfg = brain_yaml();
    cfg.validate().unwrap();
    let mut tables = cfg.clone();
    let paper = NetworkConfig::paper();
    for (name, p) in tables.projections.iter_mut() {
        let q = &paper.projections[name];
        assert!(p.gain.is_finite() && p.gain > 0.0, "{name}.gain");
        p.gain = q.gain;
    }
    assert!(cfg.learning_rate > 0.0 && cfg.learning_rate <= 1.0);
    tables.learning_rate = paper.learning_rate;
    assert_eq!(tables, paper);
    let net = Network::new(&cfg, 1).unwrap();
    let s = net.population("sensory").unwrap();
    let m = net.population("motor").unwrap();
    assert_eq!(net.population_info(s), Some(("sensory", 100)));
    assert_eq!(net.population_info(m), Some(("motor", 200)));
    for (g, start, len) in [
        ("tarL", 0, 25),
        ("tarR", 25, 25),
        ("obsL", 50, 25),
        ("obsR", 75, 25),
    ] {
        let info = net.group_info(net.group(g).unwrap()).unwrap();
        assert_eq!(
            (info.population, info.start, info.len),
            (s, start, len),
            "{g}"
        );
    }
    let w = net
        .weights(net.projection("sensory_to_motor").unwrap())
        .unwrap();
    assert_eq!(w.len(), 20_000);
    assert!(w.iter().all(|&x| x == 1.0));
    let labels: Vec<String> = net
        .group_mean_weights()
        .into_iter()
        .map(|g| g.label)
        .collect();
    assert_eq!(
        labels,
        [
            "tarL->ML", "tarL->MR", "tarR->ML", "tarR->MR", "obsL->ML", "obsL->MR", "obsR->ML",
            "obsR->MR"
        ]
    );
}

#[test]
fn config_errors_name_the_field() {
    let check = |edit: &dyn Fn(&mut NetworkConfig), field: &str, needle: &str| {
        let mut cfg = NetworkConfig::paper();
        edit(&mut cfg);
        let err = cfg.validate().unwrap_err();
        assert_eq!(err.field, field, "{err}");
        assert!(err.to_string().contains(needle), "{err}");
        assert!(Network::new(&cfg, 0).is_err());
    };
    check(
        &|c| c.populations.get_mut("sensory").unwrap().group_sizes[2] = -5,
        "network.populations.sensory.group_sizes[2]",
        "must be > 0, got -5",
    );
    check(
        &|c| c.populations.get_mut("sensory").unwrap().group_sizes[0] = 0,
        "network.populations.sensory.group_sizes[0]",
        "> 0",
    );
    check(
        &|c| c.populations.get_mut("sensory").unwrap().group_sizes[0] = 30,
        "network.populations.sensory.group_sizes",
        "sum to 105 but the population has size 100",
    );
    check(
        &|c| c.populations.get_mut("motor").unwrap().size = 0,
        "network.populations.motor.size",
        "> 0",
    );
    check(
        &|c| c.projections.get_mut("sensory_to_motor").unwrap().w_min = -0.5,
        "network.projections.sensory_to_motor.w_min",
        ">= 0",
    );
    check(
        &|c| {
            let p = c.projections.get_mut("sensory_to_motor").unwrap();
            p.w_min = 3.0;
            p.w_max = 2.0;
        },
        "network.projections.sensory_to_motor.w_max",
        "must be >= w_min",
    );
    check(
        &|c| c.projections.get_mut("sensory_to_motor").unwrap().post = "legs".into(),
        "network.projections.sensory_to_motor.post",
        "no population named \"legs\"",
    );
    check(
        &|c| {
            c.projections
                .get_mut("sensory_to_motor")
                .unwrap()
                .connection_probability = 0.0
        },
        "network.projections.sensory_to_motor.connection_probability",
        "(0, 1]",
    );
    check(
        &|c| c.populations.get_mut("motor").unwrap().izhikevich.a = f64::NAN,
        "network.populations.motor.izhikevich.a",
        "finite",
    );
    check(
        &|c| c.populations.get_mut("motor").unwrap().group_names[1] = "tarL".into(),
        "network.populations.sensory.group_names[0]",
        "used twice",
    );
    check(&|c| c.dopamine.min = 0.5, "network.dopamine.min", "<= 0");
    check(
        &|c| c.projections.get_mut("sensory_to_motor").unwrap().gain = 1e300,
        "network.projections.sensory_to_motor.gain",
        "gain × w_max",
    );
    check(
        &|c| c.plasticity.eligibility_decay = 1e-310,
        "network.plasticity.eligibility_decay",
        ">= 1e-6",
    );
    check(
        &|c| c.plasticity.update_period_ms = 0,
        "network.plasticity.update_period_ms",
        "[1",
    );
    check(&|c| c.learning_rate = -1.0, "network.learning_rate", ">= 0");
    // Unknown keys are refused by the parser.
    let yaml = "populations: {}\nprojections: {}\nplasticity: {trace_decay_per_ms: 0.99, trace_on_spike: set, a_plus: 1, a_minus: -1.1, eligibility_decay: 0.95, update_period_ms: 5}\ndopamine: {decay_per_ms: 0.995, min: -1, max: 1}\nlearning_rate: 1\nbogus: 3\n";
    let err = serde_yaml_ng::from_str::<NetworkConfig>(yaml).unwrap_err();
    assert!(err.to_string().contains("bogus"), "{err}");
}

#[test]
fn bad_inputs_are_errors_and_change_nothing() {
    let mut net = Network::new(&NetworkConfig::paper(), 3).unwrap();
    let s = net.population("sensory").unwrap();
    let g = net.group("tarL").unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            net.set_group_current(g, bad),
            Err(InputError::NotFinite { .. })
        ));
        assert!(net.reward(bad).is_err());
        assert!(
            net.set_noise(
                s,
                Noise {
                    mean: bad,
                    std: 1.0
                }
            )
            .is_err()
        );
        assert!(
            net.set_noise(
                s,
                Noise {
                    mean: 0.0,
                    std: bad
                }
            )
            .is_err()
        );
        assert!(net.set_learning(Learning::On { rate: bad }).is_err());
        let mut c = vec![5.0; 100];
        c[17] = bad;
        let err = net.set_neuron_currents(s, &c).unwrap_err();
        assert!(err.to_string().contains("neuron 17"), "{err}");
    }
    assert!(net.set_group_current(g, 1e9).is_err());
    assert!(
        net.set_noise(
            s,
            Noise {
                mean: 0.0,
                std: -1.0
            }
        )
        .is_err()
    );
    assert!(matches!(
        net.set_neuron_currents(s, &[1.0; 99]),
        Err(InputError::Length {
            expected: 100,
            got: 99,
            ..
        })
    ));
    assert!(net.set_learning(Learning::On { rate: -0.1 }).is_err());
    // Nothing was applied: the network is still silent and at rest.
    assert_eq!(net.dopamine(), 0.0);
    for _ in 0..200 {
        assert!(net.step().is_empty());
    }
    // Ids of another network are refused, not a panic.
    let mut small = Network::new(&NetworkConfig::scaled(4, 2), 0).unwrap();
    assert!(
        small
            .force_spike(NeuronId {
                population: s,
                index: 99
            })
            .is_err()
    );
    let other = Network::new(&NetworkConfig::paper(), 0).unwrap();
    let proj = other.projection("sensory_to_motor").unwrap();
    assert!(small.weights(proj).is_ok());
}

#[test]
fn dopamine_never_leaves_its_bounds() {
    let mut net = Network::new(&NetworkConfig::paper(), 0).unwrap();
    let mut x = 0x1234_5678u64;
    for k in 0..10_000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let r = match k % 5 {
            0 => f64::MAX,
            1 => -f64::MAX,
            2 => (x as f64 / u64::MAX as f64 - 0.5) * 7.0,
            3 => 1e-300,
            _ => -0.3,
        };
        net.reward(r).unwrap();
        assert!((-1.0..=1.0).contains(&net.dopamine()), "{}", net.dopamine());
        if k % 3 == 0 {
            net.step();
        }
    }
    net.reward(5.0).unwrap();
    assert_eq!(net.dopamine(), 1.0);
    net.reward(-50.0).unwrap();
    assert_eq!(net.dopamine(), -1.0);
}

/// The paper's network with gain 0 (so only the spikes we cause happen).
fn silent_paper(engine: Engine) -> Network {
    let mut cfg = NetworkConfig::paper();
    cfg.projections.get_mut("sensory_to_motor").unwrap().gain = 0.0;
    Network::with_engine(&cfg, 9, engine).unwrap()
}

/// Fires sensory group `pre` (by a strong current for one step) and motor
/// group `post` (forced) `lag` ms later (negative: before), then gives
/// `reward` and runs 3 s. Returns the weights' change per (pre, post) group.
fn pairing(
    engine: Engine,
    pre: &str,
    post: &str,
    lag: i64,
    reward: f64,
) -> Vec<(String, Vec<f64>)> {
    let mut net = silent_paper(engine);
    let proj = net.projection("sensory_to_motor").unwrap();
    let gpre = net.group(pre).unwrap();
    let gpost = net.group(post).unwrap();
    net.run(100);
    let t0 = 100 + lag.min(0).unsigned_abs() as i64;
    let (t_pre, t_post) = (t0, t0 + lag);
    for t in 100..=t0.max(t_post) {
        if t == t_pre {
            net.set_group_current(gpre, 200.0).unwrap();
        }
        if t == t_post {
            net.force_group_spike(gpost).unwrap();
        }
        let spikes = net.step().to_vec();
        net.set_group_current(gpre, 0.0).unwrap();
        let want = (t == t_pre) as usize * 25 + (t == t_post) as usize * 100;
        assert_eq!(spikes.len(), want, "step {t}");
    }
    net.run(20);
    net.reward(reward).unwrap();
    net.run(3000);
    let w = net.weights(proj).unwrap();
    let mut out = Vec::new();
    for gi in ["tarL", "tarR", "obsL", "obsR"] {
        for gj in ["ML", "MR"] {
            let a = net.group_info(net.group(gi).unwrap()).unwrap().range();
            let b = net.group_info(net.group(gj).unwrap()).unwrap().range();
            let mut d = Vec::new();
            for i in a {
                for j in b.clone() {
                    d.push(w[i * 200 + j] - 1.0);
                }
            }
            out.push((format!("{gi}->{gj}"), d));
        }
    }
    out
}

#[test]
fn causal_pairing_then_reward_strengthens_exactly_the_paired_synapses() {
    for engine in ENGINES {
        let groups = pairing(engine, "tarL", "MR", 5, 1.0);
        for (label, d) in &groups {
            if label == "tarL->MR" {
                assert!(
                    d.iter().all(|&x| x > 0.01),
                    "{engine:?} {label}: {:?}",
                    &d[..3]
                );
                assert!(d.iter().all(|&x| x == d[0]), "{label}: all pairs alike");
            } else {
                assert!(d.iter().all(|&x| x == 0.0), "{engine:?} {label} changed");
            }
        }
    }
}

#[test]
fn causal_pairing_then_punishment_weakens_them() {
    for engine in ENGINES {
        for (label, d) in pairing(engine, "obsR", "ML", 3, -1.0) {
            if label == "obsR->ML" {
                assert!(d.iter().all(|&x| x < -0.01), "{engine:?} {label}");
            } else {
                assert!(d.iter().all(|&x| x == 0.0), "{engine:?} {label}");
            }
        }
    }
}

#[test]
fn anti_causal_pairing_then_reward_weakens_them() {
    for engine in ENGINES {
        for (label, d) in pairing(engine, "tarR", "ML", -4, 1.0) {
            if label == "tarR->ML" {
                assert!(d.iter().all(|&x| x < -0.01), "{engine:?} {label}");
            } else {
                assert!(d.iter().all(|&x| x == 0.0), "{engine:?} {label}");
            }
        }
    }
}

#[test]
fn same_step_spikes_do_not_pair() {
    for engine in ENGINES {
        for (label, d) in pairing(engine, "obsL", "MR", 0, 1.0) {
            assert!(d.iter().all(|&x| x == 0.0), "{engine:?} {label}");
        }
    }
}

#[test]
fn frozen_mode_keeps_weights_bit_identical() {
    for engine in ENGINES {
        let mut net = benchmark_network(100, 200, 5, engine).unwrap();
        run_benchmark_protocol(&mut net, 1200);
        let proj = net.projection("sensory_to_motor").unwrap();
        net.set_learning(Learning::Frozen).unwrap();
        let before: Vec<u64> = net
            .weights(proj)
            .unwrap()
            .iter()
            .map(|w| w.to_bits())
            .collect();
        net.reward(1.0).unwrap();
        run_benchmark_protocol(&mut net, 2500);
        net.reward(-1.0).unwrap();
        run_benchmark_protocol(&mut net, 500);
        let after: Vec<u64> = net
            .weights(proj)
            .unwrap()
            .iter()
            .map(|w| w.to_bits())
            .collect();
        assert!(before == after, "{engine:?}: weights changed while frozen");
        // Eligibility kept evolving (documented), and learning resumes.
        assert!(net.eligibility(proj).unwrap().iter().any(|&e| e != 0.0));
        net.set_learning(Learning::On { rate: 1.0 }).unwrap();
        net.reward(1.0).unwrap();
        run_benchmark_protocol(&mut net, 100);
        let resumed: Vec<u64> = net
            .weights(proj)
            .unwrap()
            .iter()
            .map(|w| w.to_bits())
            .collect();
        assert!(resumed != after, "{engine:?}: learning did not resume");
    }
}

#[test]
fn learning_rate_scales_the_first_update() {
    use snn_nav_spiking::probe::{SynapseProtocol, synapse_trajectory};
    let mut p = SynapseProtocol::table_2(vec![10], vec![15], 600);
    p.reward_ms = vec![500];
    let full = synapse_trajectory(&p, Engine::Dense).unwrap();
    p.learning_rate = 0.5;
    let half = synapse_trajectory(&p, Engine::Lazy).unwrap();
    let (df, dh) = (full.w[500] - 1.0, half.w[500] - 1.0);
    assert!((dh - 0.5 * df).abs() < 1e-15, "{df} {dh}");
}

#[test]
fn spike_counts_without_names_equal_the_named_ones() {
    let mut a = benchmark_network(100, 200, 2, Engine::Lazy).unwrap();
    let mut b = a.clone();
    let mut out = vec![7; 3];
    for ms in [300, 1, 0, 250] {
        a.run(ms);
        b.run(ms);
        let named = a.take_group_spike_counts();
        let window = b.take_group_spike_counts_into(&mut out);
        assert_eq!(window, named.window_ms);
        assert_eq!(
            out,
            named.groups.iter().map(|g| g.spikes).collect::<Vec<_>>()
        );
    }
}

#[test]
fn spike_counts_raster_and_group_weights() {
    let mut net = benchmark_network(100, 200, 2, Engine::Lazy).unwrap();
    net.enable_raster(500);
    let mut total = 0;
    for _ in 0..300 {
        total += net.step().len();
    }
    let c = net.take_group_spike_counts();
    assert_eq!(c.window_ms, 300);
    assert_eq!(
        c.groups.iter().map(|g| g.spikes).sum::<u64>() as usize,
        total
    );
    assert_eq!(c.groups.len(), 6);
    assert!(c.get("tarL").unwrap() > 0 && c.get("MR").is_some());
    let c2 = net.take_group_spike_counts();
    assert_eq!(
        (
            c2.window_ms,
            c2.groups.iter().map(|g| g.spikes).sum::<u64>()
        ),
        (0, 0)
    );
    let r = net.raster();
    assert_eq!(r.len(), total.min(500));
    assert_eq!(r.truncated(), total > 500);
    assert_eq!(r.dropped() as usize, total.saturating_sub(500));
    let times: Vec<u64> = r.spikes().map(|s| s.time_ms).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]) && *times.last().unwrap() <= 300);
    run_benchmark_protocol(&mut net, 3000);
    let gw = net.group_mean_weights();
    assert_eq!(gw.len(), 8);
    let w = net
        .weights(net.projection("sensory_to_motor").unwrap())
        .unwrap();
    let mean: f64 = (0..25)
        .flat_map(|i| (100..200).map(move |j| (i, j)))
        .map(|(i, j)| w[i * 200 + j])
        .sum::<f64>()
        / 2500.0;
    let tarl_mr = gw.iter().find(|g| g.label == "tarL->MR").unwrap();
    assert_eq!(tarl_mr.synapses, 2500);
    assert!((tarl_mr.mean - mean).abs() < 1e-12);
    assert!(gw.iter().any(|g| g.mean != 1.0), "weights learned");
}

#[test]
fn same_seed_same_spikes_other_seed_other_spikes() {
    let run = |seed| {
        let mut net = benchmark_network(100, 200, seed, Engine::Lazy).unwrap();
        (0..500).map(|_| net.step().to_vec()).collect::<Vec<_>>()
    };
    assert_eq!(run(4), run(4));
    assert_ne!(run(4), run(5));
}

#[test]
fn noise_is_switched_per_group_at_run_time() {
    let mut net = Network::new(&NetworkConfig::paper(), 8).unwrap();
    let motor = net.population("motor").unwrap();
    let ml = net.group("ML").unwrap();
    // Babbling on the left motor group only.
    net.set_group_noise(
        ml,
        Noise {
            mean: 6.0,
            std: 3.0,
        },
    )
    .unwrap();
    net.run(1000);
    let c = net.take_group_spike_counts();
    assert!(
        c.get("ML").unwrap() > 500 && c.get("MR").unwrap() == 0,
        "{c:?}"
    );
    // Unbiased background on all motor neurons.
    net.set_noise(
        motor,
        Noise {
            mean: 5.0,
            std: 2.0,
        },
    )
    .unwrap();
    net.run(1000);
    let c = net.take_group_spike_counts();
    let (l, r) = (c.get("ML").unwrap() as f64, c.get("MR").unwrap() as f64);
    assert!(l > 100.0 && (l - r).abs() / (l + r) < 0.2, "{l} {r}");
    net.set_noise(motor, Noise::OFF).unwrap();
    net.run(300);
    net.take_group_spike_counts();
    net.run(1000);
    assert_eq!(net.take_group_spike_counts().get("ML"), Some(0));
}

#[test]
fn a_spike_reaches_its_target_one_step_later() {
    // One pre neuron, one post neuron, a gain so strong that one spike makes
    // the post neuron fire: it fires in the step after the pre spike.
    let mut cfg = NetworkConfig::scaled(4, 2);
    let p = cfg.projections.get_mut("sensory_to_motor").unwrap();
    p.gain = 1000.0;
    p.plastic = false;
    for engine in ENGINES {
        let mut net = Network::with_engine(&cfg, 1, engine).unwrap();
        let s = net.population("sensory").unwrap();
        let m = net.population("motor").unwrap();
        net.run(10);
        net.force_spike(NeuronId {
            population: s,
            index: 2,
        })
        .unwrap();
        assert_eq!(
            net.step(),
            &[NeuronId {
                population: s,
                index: 2
            }]
        );
        let next = net.step().to_vec();
        assert_eq!(
            next,
            vec![
                NeuronId {
                    population: m,
                    index: 0
                },
                NeuronId {
                    population: m,
                    index: 1
                }
            ]
        );
        assert!(net.step().is_empty());
    }
}

#[test]
fn reward_before_a_step_counts_for_that_steps_weight_update() {
    use snn_nav_spiking::probe::{SynapseProtocol, synapse_trajectory};
    // Reward before step 500 (an update step) moves w at 500; before 501,
    // only at 505.
    let mut p = SynapseProtocol::table_2(vec![10], vec![15], 510);
    p.reward_ms = vec![500];
    let a = synapse_trajectory(&p, Engine::Dense).unwrap();
    p.reward_ms = vec![501];
    let b = synapse_trajectory(&p, Engine::Dense).unwrap();
    assert!(a.w[500] > 1.0 && a.w[499] == 1.0);
    assert!(b.w[504] == 1.0 && b.w[505] > 1.0);
}
