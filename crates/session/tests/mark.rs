//! Marks and resumes: a session rebuilt from a mark taken at an episode
//! start goes on exactly as the original, faults and budget included.

use snn_nav_config::{ParamFile, shipped};
use snn_nav_reward::RewardConfig;
use snn_nav_session::{
    Command, Event, FaultConfig, Frame, ScenarioSource, Session, SessionConfig, SessionMark,
};
use snn_nav_world::WorldConfig;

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

fn cfg() -> SessionConfig {
    SessionConfig {
        control_period: 0.01,
        noise_seed: 3,
        faults: FaultConfig {
            sensor_drop: 0.2,
            sensor_delay: 3,
            seed: 9,
        },
    }
}

/// A command that depends on what is sensed, so that any difference in
/// the readings shows in the trajectory.
fn command(f: &Frame) -> Command {
    let r = f.readings.ultrasonic.map(|u| u.range);
    Command::Twist {
        linear: 0.2,
        angular: if r[0] < r[1] { -0.7 } else { 0.4 },
    }
}

/// A frame's bits, everything the controller could see.
fn bits(f: &Frame) -> Vec<u64> {
    let mut v = vec![
        f.time_ns,
        u64::from(f.episode),
        f.pose.x.to_bits(),
        f.pose.y.to_bits(),
        f.pose.theta.to_bits(),
        f.reward.value.to_bits(),
        u64::from(f.terminal.is_some()),
    ];
    v.extend(snn_nav_session::reading_bits(&f.readings).map(u64::from));
    v.extend(f.lost.map(u64::from));
    v
}

/// Runs to the end, marking after the `Started` event of episode
/// `mark_at`; returns the trace after the mark, and the mark.
fn run(s: &mut Session, mark_at: Option<u32>) -> (Vec<Vec<u64>>, Vec<Event>, Option<SessionMark>) {
    let mut trace = Vec::new();
    let mut events = Vec::new();
    let mut mark = None;
    while let Some(f) = s.frame() {
        if mark.is_some() || mark_at.is_none() {
            trace.push(bits(&f));
        }
        let r = s.apply(command(&f)).unwrap();
        if mark.is_some() || mark_at.is_none() {
            events.extend(r.events.iter().cloned());
        }
        for e in &r.events {
            if let Event::Started { episode, .. } = e
                && Some(*episode) == mark_at
            {
                mark = Some(s.mark().unwrap());
            }
        }
    }
    (trace, events, mark)
}

#[test]
fn resumed_session_goes_on_exactly() {
    let (w, r) = configs();
    let source = ScenarioSource::Generated {
        seed: 21,
        episodes: None,
    };
    let (mut s, _) = Session::new(w.clone(), r.clone(), &cfg(), source.clone()).unwrap();
    s.begin_with_budget(source, Some(120.0)).unwrap();
    // Mid-episode, no mark.
    s.frame();
    assert!(s.mark().unwrap_err().to_string().contains("under way"));
    let (trace, events, mark) = run(&mut s, Some(1));
    let mark = mark.expect("episode 1 started within the budget");
    assert_eq!(mark.history.len(), 4, "the latency queue is carried");
    // Through JSON, as a checkpoint carries it.
    let json = serde_json::to_string(&mark).unwrap();
    let mark: SessionMark = serde_json::from_str(&json).unwrap();

    let mut resumed = Session::resume(w.clone(), r.clone(), &cfg(), mark.clone()).unwrap();
    let (trace2, events2, _) = run(&mut resumed, None);
    assert!(trace.len() > 100);
    assert_eq!(trace, trace2);
    assert_eq!(events, events2);
    assert!(matches!(events2.last(), Some(Event::Finished)));

    // Another config is refused.
    let mut other = cfg();
    other.noise_seed = 4;
    let e = Session::resume(w, r, &other, mark).err().unwrap();
    assert!(e.to_string().contains("noise_seed"), "{e}");
}
