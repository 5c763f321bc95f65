//! The group means sampled during testing (one sample serves the whole
//! frozen phase) are the network's real group means, and training's
//! samples are fresh.

mod common;

use common::{brain, setup};
use snn_nav_experiment::{Controller, run_experiment};

#[test]
fn testing_samples_are_the_frozen_weights_and_training_samples_move() {
    let (mut setup, cfg) = setup();
    setup.protocol.train.sim_seconds = 60.0;
    let mut c = brain(&cfg);
    let r = run_experiment(&setup, &mut c, true).unwrap();
    let train = &r.train.weights;
    assert!(train.len() >= 50);
    assert!(
        train.windows(2).any(|w| w[0].groups != w[1].groups),
        "training's samples must follow the weights"
    );
    let test = &r.test.weights;
    assert!(test.len() > 10);
    // What the frozen network really holds after the phase, computed anew.
    let now = c.brain().group_weights();
    assert!(test.iter().all(|s| s.groups == now));
    // The last training sample was taken before the end of training, so
    // the weights moved on after it.
    assert_ne!(train.last().unwrap().groups, now);
    // And through the controller, still in the testing phase, the same.
    assert_eq!(c.group_weights(), Some(now));
}
