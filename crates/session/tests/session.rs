//! The episode protocol: frames, terminal frames, time, budgets, replay.

use snn_nav_config::{ParamFile, shipped};
use snn_nav_reward::{Cause, RewardConfig};
use snn_nav_session::{Command, Event, FaultConfig, ScenarioSource, Session, SessionConfig};
use snn_nav_world::{Outcome, ScenarioSet, WorldConfig};

fn configs() -> (WorldConfig, RewardConfig) {
    let p = ParamFile::parse(shipped::SIMULATOR, "config/simulator.yaml")
        .unwrap()
        .node_params("/", "simulator")
        .unwrap();
    (
        p.deserialize_at(&["world"]).unwrap(),
        p.deserialize_at(&["reward"]).unwrap(),
    )
}

fn session(source: ScenarioSource) -> (Session, Event) {
    session_with(source, FaultConfig::default())
}

fn session_with(source: ScenarioSource, faults: FaultConfig) -> (Session, Event) {
    let (w, r) = configs();
    let cfg = SessionConfig {
        control_period: 0.01,
        noise_seed: 3,
        faults,
    };
    Session::new(w, r, &cfg, source).unwrap()
}

const FORWARD: Command = Command::Twist {
    linear: 0.2,
    angular: 0.0,
};

#[test]
fn straight_drive_ends_each_episode_with_one_terminal_frame() {
    let (mut s, started) = session(ScenarioSource::Generated {
        seed: 11,
        episodes: Some(3),
    });
    assert!(matches!(started, Event::Started { episode: 0, .. }));
    let mut last_ns = None;
    let mut ended = Vec::new();
    let mut frames = 0;
    while let Some(f) = s.frame() {
        frames += 1;
        assert!(last_ns.is_none_or(|t| f.time_ns > t), "time must increase");
        last_ns = Some(f.time_ns);
        if let Some(outcome) = f.terminal {
            // The terminal frame carries the outcome's reward.
            match outcome {
                Outcome::Collided => assert_eq!(f.reward.cause, Cause::Collision),
                Outcome::Reached => assert_eq!(f.reward.cause, Cause::TargetReached),
                Outcome::TimedOut => {}
            }
        }
        let r = s.apply(FORWARD).unwrap();
        for e in r.events {
            if let Event::Ended { outcome, .. } = e {
                ended.push(outcome);
            }
        }
        assert!(frames < 3 * 6100, "episodes must end");
    }
    assert_eq!(ended.len(), 3);
    assert!(s.finished());
}

#[test]
fn same_seed_same_frames() {
    let run = || {
        let (mut s, _) = session(ScenarioSource::Generated {
            seed: 5,
            episodes: Some(2),
        });
        let mut trace = Vec::new();
        let mut k = 0u32;
        while let Some(f) = s.frame() {
            trace.push((
                f.time_ns,
                f.pose.x.to_bits(),
                f.readings.ultrasonic[0].range.to_bits(),
            ));
            let turn = if (k / 50).is_multiple_of(2) {
                0.8
            } else {
                -0.8
            };
            s.apply(Command::Twist {
                linear: 0.15,
                angular: turn,
            })
            .unwrap();
            k += 1;
        }
        trace
    };
    assert_eq!(run(), run());
}

#[test]
fn budget_truncates_the_episode_in_progress() {
    let (mut s, _) = session(ScenarioSource::Generated {
        seed: 2,
        episodes: None,
    });
    s.begin_with_budget(
        ScenarioSource::Generated {
            seed: 2,
            episodes: None,
        },
        Some(1.0),
    )
    .unwrap();
    let mut n = 0;
    let mut events = Vec::new();
    while s.frame().is_some() {
        events.extend(s.apply(Command::Stop).unwrap().events);
        n += 1;
    }
    assert_eq!(n, 100, "1 s at 10 ms per frame");
    assert!(
        matches!(
            events[..],
            [Event::Truncated { episode: 0, .. }, Event::Finished]
        ),
        "{events:?}"
    );
}

#[test]
fn replayed_scenarios_are_used_in_order() {
    let (w, _) = configs();
    let set = ScenarioSet::generate(&w, 100, 2).unwrap();
    let (s, started) = session(ScenarioSource::Replay(set.clone()));
    let Event::Started { target, .. } = started else {
        panic!("expected Started")
    };
    assert_eq!(target, set.scenarios[0].target.position);
    assert_eq!(s.world().scenario(), &set.scenarios[0]);
}

#[test]
fn refused_command_stops_the_robot_and_is_reported() {
    let (mut s, _) = session(ScenarioSource::Generated {
        seed: 9,
        episodes: Some(1),
    });
    s.apply(FORWARD).unwrap();
    let r = s
        .apply(Command::Twist {
            linear: f64::NAN,
            angular: 0.0,
        })
        .unwrap();
    assert!(r.refused.is_some());
    let f = s.frame().unwrap();
    assert_eq!(f.twist, (0.0, 0.0));
    let r = s
        .apply(Command::Twist {
            linear: 100.0,
            angular: 0.0,
        })
        .unwrap();
    assert!(r.clamped);
}

#[test]
fn frames_are_computed_once_per_period() {
    let (mut s, _) = session(ScenarioSource::Generated {
        seed: 4,
        episodes: Some(1),
    });
    let a = s.frame().unwrap();
    let b = s.frame().unwrap();
    assert_eq!(a.time_ns, b.time_ns);
    assert_eq!(a.readings, b.readings);
}

#[test]
fn injected_losses_and_delays() {
    let faults = FaultConfig {
        sensor_drop: 0.3,
        sensor_delay: 3,
        seed: 9,
    };
    let source = || ScenarioSource::Generated {
        seed: 6,
        episodes: Some(1),
    };
    let (mut faulty, _) = session_with(source(), faults);
    let (mut clean, _) = session(source());
    let mut lost = 0usize;
    let mut clean_frames = Vec::new();
    for k in 0..2000 {
        let f = faulty.frame().unwrap();
        let c = clean.frame().unwrap();
        lost += f.lost.iter().filter(|l| **l).count();
        clean_frames.push(c.readings);
        if k >= 3 {
            // The faulty session reports what the clean one saw 3 periods ago.
            assert_eq!(f.readings, clean_frames[k - 3], "period {k}");
        }
        let cmd = Command::Twist {
            linear: 0.1,
            angular: 0.3,
        };
        faulty.apply(cmd).unwrap();
        clean.apply(cmd).unwrap();
        if faulty.finished() {
            break;
        }
    }
    let rate = lost as f64 / (4.0 * clean_frames.len() as f64);
    assert!((rate - 0.3).abs() < 0.03, "loss rate {rate}");
    let bad = FaultConfig {
        sensor_drop: 1.0,
        ..FaultConfig::default()
    };
    let (w, r) = configs();
    let cfg = SessionConfig {
        control_period: 0.01,
        noise_seed: 3,
        faults: bad,
    };
    let err = Session::new(w, r, &cfg, source())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("faults.sensor_drop"), "{err}");
}
