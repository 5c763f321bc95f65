//! The zero-sum normalisation (`plasticity.normalization: zero_sum`): a
//! sensory neuron's summed outgoing weight is what an update leaves alone
//! (before clipping), while the paper's rule moves it; only the dense engine
//! implements it, and a network with it saves and resumes exactly.

use snn_nav_spiking::{
    Engine, Learning, Network, NetworkConfig, Noise, Normalization, PlasticityConfig,
};

/// Every synapse's initial weight in [`unclipped`].
const W0: f64 = 50.0;

/// The paper's network with weights so far from their bounds that nothing
/// is clipped in a few seconds, so that the row sums are exact invariants
/// of the rule.
fn unclipped(normalization: Normalization) -> NetworkConfig {
    let mut cfg = NetworkConfig::paper();
    let p = cfg.projections.get_mut("sensory_to_motor").unwrap();
    p.w_init = W0;
    p.w_max = 2.0 * W0;
    p.gain = 4.0 / W0;
    cfg.plasticity.normalization = normalization;
    cfg
}

/// A robot-like second: the left target group and the right obstacle
/// group see something, the motor groups babble, and rewards and
/// punishments alternate, so that every row's eligibility has a common
/// part and a part that differs between the motor groups.
fn drive(net: &mut Network, ms: u64) {
    let motor = net.population("motor").unwrap();
    net.set_noise(
        motor,
        Noise {
            mean: 3.0,
            std: 3.0,
        },
    )
    .unwrap();
    let tar = net.group("tarL").unwrap();
    let obs = net.group("obsR").unwrap();
    let ml = net.group("ML").unwrap();
    for t in 0..ms {
        if t % 200 == 0 {
            let on = (t / 200) % 2 == 0;
            net.set_group_current(tar, if on { 14.0 } else { 0.0 })
                .unwrap();
            net.set_group_current(obs, if on { 0.0 } else { 10.0 })
                .unwrap();
            net.set_group_noise(
                ml,
                Noise {
                    mean: if on { 4.0 } else { 0.0 },
                    std: 1.0,
                },
            )
            .unwrap();
        }
        if t % 150 == 75 {
            net.reward(if (t / 150) % 3 == 0 { -0.5 } else { 0.8 })
                .unwrap();
        }
        net.step();
    }
}

fn row_sums(net: &Network) -> Vec<f64> {
    let p = net.projection("sensory_to_motor").unwrap();
    let w = net.weights(p).unwrap();
    w.chunks(200).map(|r| r.iter().sum()).collect()
}

#[test]
fn zero_sum_keeps_each_sensory_neurons_summed_weight_and_the_paper_rule_does_not() {
    let mut zs = Network::new(&unclipped(Normalization::ZeroSum), 5).unwrap();
    let mut paper = Network::new(&unclipped(Normalization::None), 5).unwrap();
    assert_eq!(
        zs.engine(),
        Engine::Dense,
        "Network::new picks the dense engine"
    );
    assert_eq!(paper.engine(), Engine::Lazy);
    for n in [&mut zs, &mut paper] {
        n.set_learning(Learning::On { rate: 0.01 }).unwrap();
        drive(n, 3_000);
    }
    let p = zs.projection("sensory_to_motor").unwrap();
    let w = zs.weights(p).unwrap();
    // Target-left rows (neurons 0..25): weight moved between ML and MR.
    let moved = w[..25 * 200]
        .iter()
        .map(|x| (x - W0).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-2, "zero-sum learning moved nothing: {moved}");
    for (i, s) in row_sums(&zs).iter().enumerate() {
        assert!((s - 200.0 * W0).abs() < 1e-8, "row {i}: summed weight {s}");
    }
    // The paper's rule on the same protocol changes the target rows' sums:
    // the common part that the normalisation removes is there.
    let drift = row_sums(&paper)[..25]
        .iter()
        .map(|s| (s - 200.0 * W0).abs())
        .fold(0.0, f64::max);
    assert!(drift > 1.0, "the paper's rule kept the row sums: {drift}");
}

#[test]
fn zero_sum_weights_stay_within_their_bounds() {
    let mut cfg = NetworkConfig::paper();
    cfg.plasticity.normalization = Normalization::ZeroSum;
    let mut net = Network::new(&cfg, 9).unwrap();
    // A learning rate high enough to pin weights at both bounds.
    net.set_learning(Learning::On { rate: 5.0 }).unwrap();
    drive(&mut net, 3_000);
    let p = net.projection("sensory_to_motor").unwrap();
    let w = net.weights(p).unwrap();
    assert!(w.iter().all(|&x| (0.0..=4.0).contains(&x)));
    assert!(
        w.contains(&0.0) || w.contains(&4.0),
        "no weight reached a bound"
    );
}

#[test]
fn the_lazy_engine_refuses_a_zero_sum_network() {
    let mut cfg = NetworkConfig::paper();
    cfg.plasticity.normalization = Normalization::ZeroSum;
    let e = Network::with_engine(&cfg, 1, Engine::Lazy).unwrap_err();
    assert_eq!(e.field, "plasticity.normalization");
    assert!(e.to_string().contains("dense engine"), "{e}");
    assert!(Network::with_engine(&cfg, 1, Engine::Dense).is_ok());
}

#[test]
fn a_zero_sum_network_saves_and_resumes_exactly() {
    let mut cfg = NetworkConfig::paper();
    cfg.plasticity.normalization = Normalization::ZeroSum;
    let mut straight = Network::new(&cfg, 3).unwrap();
    straight.set_learning(Learning::On { rate: 0.05 }).unwrap();
    drive(&mut straight, 1_234);
    let mut resumed = Network::decode(&straight.encode()).unwrap();
    assert_eq!(resumed.engine(), Engine::Dense);
    assert_eq!(
        resumed.config().plasticity.normalization,
        Normalization::ZeroSum
    );
    drive(&mut straight, 800);
    drive(&mut resumed, 800);
    let p = straight.projection("sensory_to_motor").unwrap();
    let bits =
        |n: &Network| -> Vec<u64> { n.weights(p).unwrap().iter().map(|x| x.to_bits()).collect() };
    assert_eq!(bits(&straight), bits(&resumed));
}

#[test]
fn a_configuration_without_the_key_is_the_papers_rule() {
    // State files and parameter files written before the option existed.
    let json = serde_json::to_value(PlasticityConfig::TABLE_2).unwrap();
    let mut without = json.clone();
    without.as_object_mut().unwrap().remove("normalization");
    let back: PlasticityConfig = serde_json::from_value(without).unwrap();
    assert_eq!(back, PlasticityConfig::TABLE_2);
    assert_eq!(json["normalization"], "none");
    let yaml: PlasticityConfig = serde_yaml_ng::from_str(
        "{trace_decay_per_ms: 0.99, trace_on_spike: set, a_plus: 1, a_minus: -1.1, \
         eligibility_decay: 0.95, update_period_ms: 5, normalization: zero_sum}",
    )
    .unwrap();
    assert_eq!(yaml.normalization, Normalization::ZeroSum);
}
