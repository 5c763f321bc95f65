//! Several robots on one DDS domain: four simulator/brain pairs in their own
//! namespaces run at once, and each robot's episodes equal its run alone
//! (in-process, which equals a lone DDS run: see `experiment_dds.rs`) with
//! the same seed. Any cross-talk would change them.

use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, ExperimentResult, run_experiment};
use snn_nav_launcher::dds;
use snn_nav_ros::DdsScope;

const DOMAIN: u16 = 71;

fn configs(k: u64) -> Configs {
    let overrides = [
        "launcher:protocol.train.sim_seconds:=20.0".to_owned(),
        "launcher:protocol.test.episodes:=2".into(),
        "launcher:protocol.record.raster_seconds:=0.0".into(),
        format!("launcher:seed:={}", 10 + k),
        format!("launcher:protocol.train.scenario_seed:={}", 500 + k),
    ];
    Configs::load(&[], &overrides).unwrap()
}

fn alone(c: &Configs) -> ExperimentResult {
    let mut brain = BrainController::new(c.brain.brain.clone(), c.launcher.seed, 0.0).unwrap();
    run_experiment(&c.setup(), &mut brain, true).unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn four_robots_in_namespaces_do_not_hear_each_other() {
    let mut runs = Vec::new();
    for k in 0..4u64 {
        runs.push(tokio::spawn(async move {
            let c = configs(k);
            let place = dds::Placement {
                domain: DOMAIN,
                scope: DdsScope::Loopback,
                namespace: format!("/robot{k}"),
                security: Default::default(),
            };
            dds::run_dds(&c, &place, true).await.unwrap()
        }));
    }
    let mut together = Vec::new();
    for r in runs {
        together.push(r.await.unwrap());
    }
    for (k, t) in together.iter().enumerate() {
        let a = tokio::task::spawn_blocking(move || alone(&configs(k as u64)))
            .await
            .unwrap();
        for (phase, x, y) in [("train", &t.train, &a.train), ("test", &t.test, &a.test)] {
            assert_eq!(x.episodes.len(), y.episodes.len(), "robot {k} {phase}");
            for (e, f) in x.episodes.iter().zip(&y.episodes) {
                assert_eq!(
                    (e.outcome, e.duration, e.path_length),
                    (f.outcome, f.duration, f.path_length),
                    "robot {k} {phase} episode {}",
                    e.episode
                );
            }
        }
    }
}
