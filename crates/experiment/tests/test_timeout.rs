//! `protocol.test.timeout` gives testing episodes a length of their own
//! while training keeps the world's, and a bad value is refused by name.

mod common;

use common::{brain, setup};
use snn_nav_experiment::{ExperimentError, run_experiment};
use snn_nav_world::Outcome;

#[test]
fn testing_episodes_get_their_own_length() {
    let (mut setup, cfg) = setup();
    setup.protocol.train.sim_seconds = 130.0;
    setup.protocol.test.episodes = 3;
    setup.protocol.test.timeout = 4.0;
    let r = run_experiment(&setup, &mut brain(&cfg), true).unwrap();
    let test: Vec<_> = r
        .test
        .episodes
        .iter()
        .map(|e| (e.outcome, e.duration))
        .collect();
    assert_eq!(test.len(), 3);
    assert!(test.iter().all(|&(_, d)| d <= 4.0 + 1e-9), "{test:?}");
    // A robot 1.5 m or more from its target cannot reach it in 4 s at
    // 0.22 m/s: every testing episode times out at exactly 4 s (or collides).
    assert!(
        test.iter()
            .any(|&(o, d)| o == Some(Outcome::TimedOut) && (d - 4.0).abs() < 1e-6),
        "{test:?}"
    );
    let world_timeout = setup.world.episode.timeout;
    assert!(
        r.train.episodes.iter().any(|e| e.duration > 4.0),
        "training keeps the world's {world_timeout} s"
    );
    assert!(
        r.train
            .episodes
            .iter()
            .all(|e| e.duration <= world_timeout + 1e-9)
    );
}

#[test]
fn a_bad_testing_timeout_is_refused_by_name() {
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let (mut setup, cfg) = setup();
        setup.protocol.test.timeout = bad;
        match run_experiment(&setup, &mut brain(&cfg), true) {
            Err(e @ ExperimentError::Protocol { .. }) => {
                assert!(e.to_string().contains("protocol.test.timeout"), "{e}");
            }
            other => panic!("{bad}: expected a protocol error, got {other:?}"),
        }
    }
}
