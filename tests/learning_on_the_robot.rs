//! Learning on the robot, over DDS: the simulator with the `epuck2`
//! profile in real time at a `realtime_factor` above 1, its ground-truth
//! reward moved off the `reward` topic (a real robot has none), the reward
//! node judging the robot's own sensors, and the brain learning from that
//! alone (with the zero-sum rule) and periodic checkpoints, its state saved
//! on shutdown. A second brain then loads the state frozen (the state keeps
//! its rule) and drives the same robot.

mod common;

use std::time::{Duration, Instant};

use common::{client_node, collect, context, group_means};
use snn_nav_brain_node::BrainNode;
use snn_nav_config::{BrainParams, RewardParams, SimulatorParams};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::geometry_msgs::Twist;
use snn_nav_msgs::msg::{EpisodeEvent, Reward};
use snn_nav_reward_node::RewardNode;
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::qos;
use snn_nav_simulator_node::{Control, SimulatorNode};

const DOMAIN: u16 = 196;
/// Simulated seconds per wall second.
const FACTOR: f64 = 4.0;

fn params(extra: &[String]) -> Vec<String> {
    let mut o: Vec<String> = ["robot:=epuck2", "time_mode:=realtime", "use_sim_time:=true"]
        .map(String::from)
        .into();
    o.extend_from_slice(extra);
    o
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_brain_learns_from_the_reward_node_alone_and_a_second_one_loads_it_frozen() {
    let dir = tempfile::tempdir().unwrap();
    let state = dir.path().join("robot.state");
    let checkpoints = dir.path().join("checkpoints");

    // The robot: the simulator, whose own reward no brain hears.
    let sim_p = snn_nav_config::load::<SimulatorParams>(
        "/",
        "simulator",
        &[],
        &[
            "robot:=epuck2".into(),
            "time_mode:=realtime".into(),
            format!("realtime_factor:={FACTOR}"),
        ],
    )
    .unwrap();
    let sim_ctx = context(DOMAIN);
    let remap = vec![RemapRule::parse("reward:=ground_truth/reward").unwrap()];
    let (sim, sim_h) = SimulatorNode::new(&sim_ctx, "/", "simulator", remap, sim_p).unwrap();
    let sim_task = tokio::spawn(sim.run());

    // The teacher: the reward node, on the robot's sensors.
    let reward_p = snn_nav_config::load::<RewardParams>("/", "reward", &[], &params(&[])).unwrap();
    let reward_ctx = context(DOMAIN);
    let reward = RewardNode::new(&reward_ctx, "/", "reward", vec![], reward_p).unwrap();
    let (stop_reward, stopped) = tokio::sync::oneshot::channel::<()>();
    let reward_task = tokio::spawn(reward.run(async {
        let _ = stopped.await;
    }));

    let watch_ctx = context(DOMAIN);
    let mut w = client_node(&watch_ctx, "/", "watcher");
    let rewards = collect(
        w.subscription::<Reward>("reward", Reward::type_name(), qos::reliable())
            .unwrap(),
    );
    let truth = collect(
        w.subscription::<Reward>("ground_truth/reward", Reward::type_name(), qos::reliable())
            .unwrap(),
    );
    let cmds = collect(
        w.subscription::<Twist>("cmd_vel", Twist::type_name(), qos::reliable())
            .unwrap(),
    );
    let episodes = collect(
        w.subscription::<EpisodeEvent>("episode", EpisodeEvent::type_name(), qos::events())
            .unwrap(),
    );

    // The learner, from scratch, with the rule the README gives for
    // learning from the reward node.
    let learner_p = snn_nav_config::load::<BrainParams>(
        "/",
        "brain",
        &[],
        &params(&[
            "phase:=train".into(),
            "network.plasticity.normalization:=zero_sum".into(),
            format!("state_file:={}", state.display()),
            format!("checkpoint.dir:={}", checkpoints.display()),
            "checkpoint.interval:=10.0".into(),
        ]),
    )
    .unwrap();
    let learner_ctx = context(DOMAIN);
    let (learner, learner_h) =
        BrainNode::new(&learner_ctx, "/", "brain", vec![], learner_p.clone()).unwrap();
    // What it starts from: the fresh network of its parameters and seed.
    let fresh = snn_nav_brain::Brain::new(learner_p.brain.clone(), learner_p.node.seed).unwrap();
    let initial = group_means(fresh.network());
    let learner_task = tokio::spawn(learner.run());

    // Until it drives, then about 60 simulated seconds of learning.
    let deadline = Instant::now() + Duration::from_secs(20);
    while !cmds.lock().unwrap().iter().any(|c| c.linear.x > 0.01) {
        assert!(Instant::now() < deadline, "the learner never drove");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    tokio::time::sleep(Duration::from_secs_f64(60.0 / FACTOR)).await;
    let learnt = group_means(&learner_h.snapshot().await.unwrap());
    assert!(learner_h.shutdown());
    learner_task.await.unwrap().unwrap();

    // It heard the reward node, which judged and punished or rewarded.
    let judged: Vec<f32> = rewards.lock().unwrap().iter().map(|r| r.reward).collect();
    assert!(judged.len() > 1000, "{} rewards", judged.len());
    assert!(
        judged.iter().any(|&r| r != 0.0),
        "the reward node never judged"
    );
    // The simulator's reward went elsewhere, and differs from the node's.
    assert!(!truth.lock().unwrap().is_empty());
    // It learnt: the weights moved, the state and checkpoints are written.
    assert!(initial.values().all(|&v| v == 1.0), "{initial:?}");
    assert!(learnt != initial, "no weight moved: {learnt:?}");
    assert!(state.exists());
    let ck = std::fs::read_dir(&checkpoints).unwrap().count();
    assert!(ck >= 1, "{ck} checkpoints");

    // A second brain loads the state, frozen, and drives the same robot.
    let test_p = snn_nav_config::load::<BrainParams>(
        "/",
        "brain",
        &[],
        &params(&[
            "phase:=test".into(),
            format!("state_file:={}", state.display()),
        ]),
    )
    .unwrap();
    let test_ctx = context(DOMAIN);
    let (tester, tester_h) = BrainNode::new(&test_ctx, "/", "brain", vec![], test_p).unwrap();
    let tester_task = tokio::spawn(tester.run());
    let loaded = group_means(&tester_h.snapshot().await.unwrap());
    let saved = snn_nav_brain_node::state::load_state(&state, &learner_p).unwrap();
    assert_eq!(loaded, group_means(&saved));
    assert_eq!(
        saved.config().plasticity.normalization,
        snn_nav_spiking::Normalization::ZeroSum
    );
    let from = cmds.lock().unwrap().len();
    let episodes_from = episodes.lock().unwrap().len();
    tokio::time::sleep(Duration::from_secs_f64(40.0 / FACTOR)).await;
    let frozen = group_means(&tester_h.snapshot().await.unwrap());
    assert!(tester_h.shutdown());
    tester_task.await.unwrap().unwrap();
    sim_h.send(Control::Shutdown);
    let _ = stop_reward.send(());
    let _ = sim_task.await;
    let _ = reward_task.await;

    let driven = cmds.lock().unwrap()[from..]
        .iter()
        .filter(|c| c.linear.x > 0.01)
        .count();
    assert!(
        driven > 100,
        "{driven} driving commands from the frozen brain"
    );
    // Frozen: testing moved no weight.
    assert_eq!(frozen, loaded);
    let outcomes: Vec<u8> = episodes.lock().unwrap()[episodes_from..]
        .iter()
        .map(|e| e.event)
        .filter(|&e| e != EpisodeEvent::STARTED)
        .collect();
    eprintln!("frozen brain, episode outcomes over 40 simulated s: {outcomes:?}");
}
