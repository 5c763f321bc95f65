//! Lockstep over DDS with lost sensor messages (fault injection in the
//! simulator node): the brain node completes each incomplete frame from its
//! held readings after `lockstep_grace` instead of deadlocking, and does
//! exactly what the in-process experiment does with the same losses.

use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, run_experiment};
use snn_nav_launcher::dds;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn lost_sensor_messages_are_held_over_dds_as_in_process() {
    let overrides = [
        "launcher:protocol.train.sim_seconds:=5.0".to_owned(),
        "launcher:protocol.test.episodes:=1".into(),
        "launcher:protocol.record.raster_seconds:=0.0".into(),
        "launcher:seed:=9".into(),
        "simulator:world.episode.timeout:=4.0".into(),
        "simulator:faults.sensor_drop:=0.02".into(),
        "simulator:faults.seed:=77".into(),
        // Generous on a loaded machine: a late message must not pass for a
        // lost one, or the runs would differ.
        "brain:lockstep_grace:=0.2".into(),
    ];
    let c = Configs::load(&[], &overrides).unwrap();
    let dds = dds::run_dds(&c, &dds::Placement::loopback(37), true)
        .await
        .unwrap();
    let mut brain = BrainController::new(c.brain.brain.clone(), c.launcher.seed, 0.0).unwrap();
    let local =
        tokio::task::spawn_blocking(move || run_experiment(&c.setup(), &mut brain, true).unwrap())
            .await
            .unwrap();
    // Losses happened and were held, not stopped for.
    assert!(
        local.train.held_periods > 20,
        "{}",
        local.train.held_periods
    );
    assert_eq!(local.train.stopped_periods, 0);
    for (phase, a, b) in [
        ("train", &dds.train, &local.train),
        ("test", &dds.test, &local.test),
    ] {
        assert_eq!(a.episodes.len(), b.episodes.len(), "{phase}: episode count");
        for (x, y) in a.episodes.iter().zip(&b.episodes) {
            assert_eq!(x.outcome, y.outcome, "{phase} episode {}", x.episode);
            assert_eq!(x.duration, y.duration, "{phase} episode {}", x.episode);
            assert_eq!(
                x.path_length, y.path_length,
                "{phase} episode {}",
                x.episode
            );
        }
    }
}
