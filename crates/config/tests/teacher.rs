//! The in-process experiment's teacher: with `protocol.train.teacher:
//! sensors` the brain learns from the reward node's rule, as configured for
//! the reward node (its file, its robot profile, `reward:` overrides), and
//! a rule that gives nothing teaches nothing.

use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, Teacher, run_experiment};

fn configs(extra: &[&str]) -> Configs {
    let mut o: Vec<String> = vec![
        "launcher:protocol.train.sim_seconds:=120.0".into(),
        "launcher:protocol.test.episodes:=1".into(),
    ];
    o.extend(extra.iter().map(|s| s.to_string()));
    Configs::load(&[], &o).expect("configs")
}

#[test]
fn the_sensor_teacher_uses_the_reward_nodes_rule() {
    let c = configs(&[
        "launcher:protocol.train.teacher:=sensors",
        "reward:rule.intensity_gain:=0.5",
    ]);
    let s = c.setup();
    assert_eq!(s.protocol.train.teacher, Teacher::Sensors);
    assert_eq!(s.sensor_rule.as_ref().unwrap().intensity_gain, 0.5);
    // The robot profile reaches the reward node's rule too.
    let e = configs(&["robot:=epuck2"]).setup();
    let shipped = configs(&[]).setup();
    assert_ne!(
        e.sensor_rule.unwrap().reached_intensity,
        shipped.sensor_rule.unwrap().reached_intensity
    );
    // One robot for every node.
    let err = Configs::load(&[], &["reward:robot:=epuck2".into()]).unwrap_err();
    assert!(err.to_string().contains("reward:robot"), "{err}");
}

#[test]
fn a_rule_that_gives_nothing_teaches_nothing() {
    let silent = [
        "reward:rule.target_reached:=0.0",
        "reward:rule.collision:=0.0",
        "reward:rule.near_obstacle.gain:=0.0",
        "reward:rule.intensity_gain:=0.0",
    ];
    let trained = |teacher: &str| {
        let mut o = vec![format!("launcher:protocol.train.teacher:={teacher}")];
        o.extend(silent.iter().map(|s| s.to_string()));
        let o: Vec<&str> = o.iter().map(String::as_str).collect();
        let c = configs(&o);
        let mut b = BrainController::new(c.brain.brain.clone(), 1, 0.0).unwrap();
        let start = b.brain().group_weights();
        let r = run_experiment(&c.setup(), &mut b, true).unwrap();
        assert!(r.train.sim_seconds >= 119.0);
        (start, b.brain().group_weights())
    };
    // The reward node's rule is silent: no dopamine, the weights stay.
    let (start, end) = trained("sensors");
    assert_eq!(start, end);
    // The simulator's ground truth (not silenced) teaches in the same run.
    let (start, end) = trained("ground_truth");
    assert_ne!(start, end);
}

#[test]
fn the_sensor_teacher_needs_a_rule() {
    let mut s = configs(&["launcher:protocol.train.teacher:=sensors"]).setup();
    s.sensor_rule = None;
    let c = configs(&[]);
    let mut b = BrainController::new(c.brain.brain.clone(), 1, 0.0).unwrap();
    let err = run_experiment(&s, &mut b, true).unwrap_err().to_string();
    assert!(err.contains("train.teacher"), "{err}");
}
