//! The experiment over DDS (both nodes in one process, lockstep) gives the
//! same episodes as the same experiment in-process, seed for seed. The DDS
//! side runs as `snn-nav run` runs it (`dds::run_dds_blocking`: one
//! thread, pinned to one CPU). Its testing episodes are given a length of
//! their own (`protocol.test.timeout`), which both paths must honour.

use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, run_experiment};
use snn_nav_launcher::dds;

/// Seconds a testing episode lasts here (training keeps the world's 60 s).
const TEST_TIMEOUT: f64 = 8.0;

#[test]
fn dds_lockstep_and_in_process_give_the_same_episodes() {
    let overrides = [
        "launcher:protocol.train.sim_seconds:=40.0".to_owned(),
        "launcher:protocol.test.episodes:=3".into(),
        format!("launcher:protocol.test.timeout:={TEST_TIMEOUT}"),
        "launcher:protocol.record.raster_seconds:=0.5".into(),
        "launcher:seed:=5".into(),
    ];
    let c = Configs::load(&[], &overrides).unwrap();
    assert!(c.launcher.dds.single_core, "the shipped setting");
    let dds = dds::run_dds_blocking(&c, &dds::Placement::loopback(31), true).unwrap();
    let mut brain = BrainController::new(
        c.brain.brain.clone(),
        c.launcher.seed,
        c.launcher.protocol.record.raster_seconds,
    )
    .unwrap();
    let local = run_experiment(&c.setup(), &mut brain, true).unwrap();
    assert!(!local.train.episodes.is_empty());
    assert_eq!(local.test.episodes.len(), 3);
    for (phase, a, b) in [
        ("train", &dds.train, &local.train),
        ("test", &dds.test, &local.test),
    ] {
        assert_eq!(a.episodes.len(), b.episodes.len(), "{phase}: episode count");
        for (x, y) in a.episodes.iter().zip(&b.episodes) {
            assert_eq!(x.outcome, y.outcome, "{phase} episode {}", x.episode);
            assert_eq!(x.scenario_seed, y.scenario_seed);
            assert_eq!(x.duration, y.duration, "{phase} episode {}", x.episode);
            assert_eq!(
                x.path_length, y.path_length,
                "{phase} episode {}",
                x.episode
            );
        }
    }
    // Testing episodes end by TEST_TIMEOUT (a barely trained robot times
    // out at it), training ones may run longer: each phase has its length.
    let timed_out = |e: &&snn_nav_experiment::EpisodeRecord| {
        e.outcome == Some(snn_nav_world::Outcome::TimedOut)
    };
    assert!(
        local
            .test
            .episodes
            .iter()
            .all(|e| e.duration <= TEST_TIMEOUT + 1e-9)
    );
    assert!(
        local
            .test
            .episodes
            .iter()
            .filter(timed_out)
            .any(|e| (e.duration - TEST_TIMEOUT).abs() < 1e-6),
        "{:?}",
        local
            .test
            .episodes
            .iter()
            .map(|e| (e.outcome, e.duration))
            .collect::<Vec<_>>()
    );
    assert!(
        local
            .train
            .episodes
            .iter()
            .any(|e| e.duration > TEST_TIMEOUT),
        "no training episode longer than the testing timeout"
    );
    // The rasters recorded inside the brain node are the in-process ones.
    assert_eq!(dds.train.raster, local.train.raster);
    assert_eq!(dds.test.raster, local.test.raster);
}
