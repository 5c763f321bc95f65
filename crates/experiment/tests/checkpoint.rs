//! Training checkpoints: resuming from any checkpoint ends with exactly the
//! results of the run it was taken from.

mod common;

use common::{brain, setup};
use snn_nav_brain::BrainConfig;
use snn_nav_experiment::checkpoint::{
    CheckpointPolicy, Checkpoints, TrainCheckpoint, run_experiment_checkpointed,
};
use snn_nav_experiment::{ExperimentResult, Setup, Teacher, run_experiment};

/// A run that checkpoints at every episode start, and its checkpoints.
fn checkpointed(
    setup: &Setup,
    cfg: &BrainConfig,
    resume: Option<&[u8]>,
) -> (ExperimentResult, Vec<Vec<u8>>) {
    let mut saved = Vec::new();
    let mut sink = |p: &[u8]| {
        saved.push(p.to_vec());
        Ok(())
    };
    let ck = Checkpoints {
        policy: CheckpointPolicy {
            every_episodes: 1,
            every_sim_seconds: 0.0,
        },
        sink: &mut sink,
        stop: None,
    };
    let r = run_experiment_checkpointed(setup, &mut brain(cfg), true, Some(ck), resume).unwrap();
    (r, saved)
}

#[test]
fn resume_from_any_checkpoint_equals_straight_through() {
    let (setup, cfg) = setup();
    let plain = run_experiment(&setup, &mut brain(&cfg), true).unwrap();
    let (straight, saved) = checkpointed(&setup, &cfg, None);
    // Checkpointing does not disturb the run.
    assert_eq!(plain, straight);
    assert!(
        saved.len() >= 3,
        "{} checkpoints in {} training episodes",
        saved.len(),
        straight.train.episodes.len()
    );
    let episodes: Vec<u32> = saved
        .iter()
        .map(|p| TrainCheckpoint::decode(p).unwrap().episode())
        .collect();
    eprintln!("checkpoints at training episodes {episodes:?}");
    for k in [0, saved.len() / 2, saved.len() - 1] {
        let (resumed, later) = checkpointed(&setup, &cfg, Some(&saved[k]));
        assert!(resumed == straight, "resumed from checkpoint {k} differs");
        // And it checkpoints where the straight run did, the same bytes.
        assert!(later == saved[k + 1..], "checkpoints after {k} differ");
    }
}

#[test]
fn resuming_a_run_taught_by_the_sensors_equals_straight_through() {
    let (mut setup, cfg) = setup();
    setup.protocol.train.sim_seconds = 150.0;
    setup.protocol.test.episodes = 1;
    setup.protocol.train.teacher = Teacher::Sensors;
    setup.sensor_rule = Some(common::sensor_rule());
    let (straight, saved) = checkpointed(&setup, &cfg, None);
    assert!(saved.len() >= 2, "{} checkpoints", saved.len());
    let k = saved.len() / 2;
    let (resumed, _) = checkpointed(&setup, &cfg, Some(&saved[k]));
    assert!(resumed == straight, "resumed from checkpoint {k} differs");
    // The sensors did the teaching: the ground truth teaches otherwise.
    let mut truth = setup.clone();
    truth.protocol.train.teacher = Teacher::GroundTruth;
    let taught = run_experiment(&truth, &mut brain(&cfg), true).unwrap();
    assert!(taught.train.weights != straight.train.weights);
    // A checkpoint of one teacher does not resume the other.
    let e = run_experiment_checkpointed(&truth, &mut brain(&cfg), true, None, Some(&saved[k]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("another protocol config"), "{e}");
}

#[test]
fn a_checkpoint_of_another_setup_or_a_broken_one_is_refused() {
    let (setup, cfg) = setup();
    let mut short = setup.clone();
    short.protocol.train.sim_seconds = 150.0;
    short.protocol.test.episodes = 1;
    let (_, saved) = checkpointed(&short, &cfg, None);
    let first = saved.first().expect("a checkpoint within 150 s").clone();

    let err = |s: &Setup, p: &[u8]| {
        run_experiment_checkpointed(s, &mut brain(&cfg), true, None, Some(p))
            .unwrap_err()
            .to_string()
    };
    let m = err(&setup, &first);
    assert!(m.contains("another protocol config"), "{m}");
    let mut world = short.clone();
    world.session.noise_seed = 8;
    let m = err(&world, &first);
    assert!(m.contains("another session config"), "{m}");
    for n in [0, 5, 100, first.len() - 1] {
        let m = err(&short, &first[..n]);
        assert!(
            m.starts_with("checkpoint:") || m.contains("truncated"),
            "{n}: {m}"
        );
    }
    // The non-learning path cannot resume.
    let m = run_experiment_checkpointed(&short, &mut brain(&cfg), false, None, Some(&first))
        .unwrap_err()
        .to_string();
    assert!(m.contains("only a training phase"), "{m}");
}
