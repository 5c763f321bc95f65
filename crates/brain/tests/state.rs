//! The brain's state round trip: encode, decode, continue = never stopped.

use snn_nav_brain::{Brain, BrainConfig, BrainError, ColourSample, Phase, SensorInput, state};
use snn_nav_config::{ParamFile, shipped};

fn config() -> BrainConfig {
    ParamFile::parse(shipped::BRAIN, "config/brain.yaml")
        .unwrap()
        .node_params("/", "brain")
        .unwrap()
        .deserialize_keys(&BrainConfig::PARAMETER_KEYS)
        .unwrap()
}

/// Period `i`'s readings and reward: the target sweeps from side to side,
/// an obstacle comes and goes, rewards now and then.
fn input(i: u32) -> (SensorInput, f32) {
    let seen = |on: bool, k: f32| ColourSample {
        r: 0.9,
        g: 0.1,
        b: 0.1,
        a: if on { 1.0 } else { 0.0 },
        intensity: if on { k } else { 0.0 },
    };
    let phase = (i / 37) % 4;
    let k = ((i % 37) as f32) / 37.0;
    let range = match (i / 53) % 3 {
        0 => [f32::INFINITY, f32::INFINITY],
        1 => [0.3 + 0.01 * (i % 20) as f32, f32::INFINITY],
        _ => [f32::NEG_INFINITY, 0.5],
    };
    let input = SensorInput {
        range,
        colour: [seen(phase == 1 || phase == 2, k), seen(phase >= 2, 1.0 - k)],
    };
    let reward = match i % 97 {
        0 => 1.0,
        50 => -1.0,
        _ => 0.0,
    };
    (input, reward)
}

fn run(b: &mut Brain, from: u32, to: u32) -> Vec<(f64, f64)> {
    (from..to)
        .map(|i| {
            let (inp, r) = input(i);
            let a = b.tick(&inp, r).unwrap();
            (a.linear, a.angular)
        })
        .collect()
}

#[test]
fn encode_decode_continue_equals_straight_through() {
    for (phase, cut) in [(Phase::Train, 230), (Phase::Test, 131)] {
        let mut straight = Brain::new(config(), 7).unwrap();
        straight.set_phase(phase).unwrap();
        run(&mut straight, 0, cut);
        let bytes = straight.encode();
        let mut resumed = Brain::decode(config(), &bytes).unwrap();
        assert_eq!(resumed.phase(), phase);
        assert_eq!(resumed.ticks(), straight.ticks());
        // Decoding loses nothing: it encodes to the same bytes.
        assert_eq!(resumed.encode(), bytes, "{phase}");
        let a = run(&mut straight, cut, cut + 400);
        let b = run(&mut resumed, cut, cut + 400);
        assert_eq!(a, b, "{phase}: actions differ after the resume");
        assert_eq!(straight.group_weights(), resumed.group_weights());
        assert_eq!(straight.last_motor_counts(), resumed.last_motor_counts());
        assert_eq!(straight.encode(), resumed.encode(), "{phase}");
        // The run did something: weights moved in training.
        if phase == Phase::Train {
            let fresh = Brain::new(config(), 7).unwrap().group_weights();
            assert_ne!(fresh, straight.group_weights());
        }
    }
}

#[test]
fn bad_states_are_errors_that_say_why() {
    let mut b = Brain::new(config(), 3).unwrap();
    run(&mut b, 0, 20);
    let bytes = b.encode();
    let msg = |r: Result<Brain, BrainError>| match r {
        Ok(_) => panic!("decoded a bad state"),
        Err(e) => e.to_string(),
    };

    // Truncated anywhere (a torn file): an error, never a panic.
    for n in (0..bytes.len()).step_by(997).chain([bytes.len() - 1]) {
        let m = msg(Brain::decode(config(), &bytes[..n]));
        assert!(m.starts_with("brain state:"), "length {n}: {m}");
    }
    // A flipped bit: the checksum.
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x10;
    assert!(msg(Brain::decode(config(), &flipped)).contains("checksum"));
    // Another kind of file, or another version.
    let net = b.network().encode();
    let m = msg(Brain::decode(config(), &net));
    assert!(
        m.contains("network-state") || m.contains("expected \"snn-nav brain\""),
        "{m}"
    );
    let payload = snn_nav_persist::open(&bytes, state::KIND, state::VERSION).unwrap();
    let v2 = snn_nav_persist::seal(state::KIND, state::VERSION + 1, payload);
    let m = msg(Brain::decode(config(), &v2));
    assert!(m.contains("version 2 is not supported"), "{m}");
    // Another network shape.
    let mut other = config();
    let motor = other.network.populations.get_mut("motor").unwrap();
    motor.size = 100;
    motor.group_sizes = vec![50, 50];
    let m = msg(Brain::decode(other, &bytes));
    assert!(m.contains("does not match the configuration"), "{m}");
    // Inner fields: a bad phase tag, trailing bytes.
    let mut p = payload.to_vec();
    p[0] = 9;
    let m = msg(Brain::decode(
        config(),
        &snn_nav_persist::seal(state::KIND, state::VERSION, &p),
    ));
    assert!(m.contains("unknown phase tag 9"), "{m}");
    let mut p = payload.to_vec();
    p.push(0);
    let m = msg(Brain::decode(
        config(),
        &snn_nav_persist::seal(state::KIND, state::VERSION, &p),
    ));
    assert!(m.contains("unexpected bytes"), "{m}");
}
