//! Why testing episodes fail: trains one brain in-process (the shipped
//! experiment, or as overridden), then runs the testing phase frame by frame
//! and reports, for every episode that did not reach the target, how often the
//! target was reported by a colour sensor, how often it was in a sensor's view
//! but not reported (occluded, or masked by a more salient obstacle), and how
//! often the robot stood still; then a summary (outcomes, reached within 30 /
//! 60 / 120 s, mean speed).
//!
//! A what-if switch, for analysis only (it uses ground truth the brain
//! never has):
//! - `--oracle all`: the colour sensors report the target whenever it is in
//!   their view, unmasked and unoccluded (salience as the simulator defines
//!   it); `--oracle memory:S`: the same, but only within S s after the target
//!   was last really reported; `--oracle clear:M`: the same, but only while
//!   both ultrasonic ranges exceed M metres.
//!
//! Testing episodes last `launcher:protocol.test.timeout` (as in the
//! experiment; training keeps the world's `episode.timeout`).
//!
//! ```sh
//! cargo run --release -p snn-nav-commands --example failure_analysis -- \
//!     [--oracle all|memory:S|clear:M] [--trace] [NODE:NAME:=VALUE ...]
//! ```
//! `--trace` prints the robot's state every 0.5 s of each failed episode.
use anyhow::{Context, bail};
use snn_nav_brain::{ColourSample, Phase};
use snn_nav_config::Configs;
use snn_nav_experiment::{BrainController, Controller, action_command, frame_input, frame_reward};
use snn_nav_session::{Event, Frame, ScenarioSource, Session};
use snn_nav_world::{Outcome, WorldConfig};

/// When ground truth replaces the colour readings.
#[derive(Clone, Copy)]
enum Oracle {
    Off,
    All,
    Memory(f64),
    Clear(f32),
}

fn parse_oracle(s: &str) -> anyhow::Result<Oracle> {
    let num = |v: &str| {
        v.parse::<f64>()
            .with_context(|| format!("--oracle {s}: bad number"))
    };
    Ok(match s.split_once(':') {
        None if s == "all" => Oracle::All,
        None if s == "none" => Oracle::Off,
        Some(("memory", v)) => Oracle::Memory(num(v)?),
        Some(("clear", v)) => Oracle::Clear(num(v)? as f32),
        _ => bail!("--oracle {s}: expected none, all, memory:S or clear:M"),
    })
}

/// What a colour sensor would report of the target alone: in view and in
/// range, salience `(1 - d / max_range) (1 - |phi| / (fov / 2))` measured
/// from the sensor's mount, as the simulator defines it.
fn unmasked_target(w: &WorldConfig, f: &Frame, side: usize) -> Option<f32> {
    let c = &w.colour;
    let m = if side == 0 { &c.left } else { &c.right };
    let gt = &f.ground_truth;
    let (tx, ty) = (
        gt.target_distance * gt.target_bearing.cos() - m.x,
        gt.target_distance * gt.target_bearing.sin() - m.y,
    );
    let d = tx.hypot(ty);
    let phi = (ty.atan2(tx) - m.yaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    let half = c.field_of_view / 2.0;
    (d <= c.max_range && phi.abs() <= half)
        .then(|| ((1.0 - d / c.max_range) * (1.0 - phi.abs() / half)) as f32)
}

#[derive(Default)]
struct EpisodeTally {
    periods: u32,
    reported: u32,
    in_view_unreported: u32,
    stopped: u32,
    trace: Vec<String>,
}

fn main() -> anyhow::Result<()> {
    let mut oracle = Oracle::Off;
    let mut trace = false;
    let mut overrides = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--oracle" => oracle = parse_oracle(&args.next().context("--oracle needs a value")?)?,
            "--trace" => trace = true,
            _ if a.starts_with("--") => bail!("unknown option {a}"),
            _ => overrides.push(a),
        }
    }
    let c = Configs::load(&[], &overrides)?;
    let setup = c.setup();
    let p = &setup.protocol;
    let brain_cfg = c.brain.brain.clone();
    let target_colour = brain_cfg.encoding.target.clone();
    let is_target = |s: &ColourSample| snn_nav_brain::is_target(s, &target_colour);

    // Training, exactly as the experiment runs it.
    let mut brain = BrainController::new(brain_cfg, c.launcher.seed, 0.0)?;
    let train_source = || ScenarioSource::Generated {
        seed: p.train.scenario_seed,
        episodes: None,
    };
    let (mut session, _) = Session::new(
        setup.world.clone(),
        setup.reward.clone(),
        &setup.session,
        train_source(),
    )?;
    let train = snn_nav_experiment::run_phase(
        &mut session,
        &mut brain,
        Phase::Train,
        train_source(),
        Some(p.train.sim_seconds),
        &p.record,
    )?;
    let r = train.rates();
    println!(
        "training: {} episodes, reached {:.1} %, collided {:.1} %",
        r.episodes,
        100.0 * r.reached,
        100.0 * r.collided
    );
    for (pre, post, w) in brain.brain().group_weights() {
        println!("  {pre}->{post} {w:.3}");
    }

    // Testing, frame by frame, with the protocol's testing episode length.
    let world = &setup.world;
    session.set_episode_timeout(p.test.timeout_in(world.episode.timeout))?;
    brain.set_phase(Phase::Test)?;
    session.begin(ScenarioSource::Generated {
        seed: p.test.scenario_seed,
        episodes: Some(p.test.episodes),
    })?;
    let mut tally = EpisodeTally::default();
    let mut last_reported = f64::NEG_INFINITY;
    let (mut reach_times, mut outcomes) = (Vec::new(), [0u32; 3]);
    let (mut path, mut time, mut commanded, mut reported, mut periods) =
        (0.0, 0.0, 0.0, 0u64, 0u64);
    while let Some(f) = session.frame() {
        let mut input = frame_input(&f);
        let now = f.time_ns as f64 * 1e-9;
        let seen = input.colour.iter().any(is_target);
        if seen {
            last_reported = now;
        }
        let in_view = [0, 1].map(|k| unmasked_target(world, &f, k));
        let use_oracle = match oracle {
            Oracle::Off => false,
            Oracle::All => true,
            Oracle::Memory(s) => now - last_reported < s,
            Oracle::Clear(m) => input.range[0].min(input.range[1]) > m,
        };
        if use_oracle {
            for (reading, sal) in input.colour.iter_mut().zip(in_view) {
                if let (Some(intensity), false) = (sal, is_target(reading)) {
                    let [r, g, b] = target_colour.colour;
                    *reading = ColourSample {
                        r,
                        g,
                        b,
                        a: 1.0,
                        intensity,
                    };
                }
            }
        }
        let a = brain.act(&input, frame_reward(&f), false)?;
        tally.periods += 1;
        tally.reported += u32::from(seen);
        tally.in_view_unreported += u32::from(!seen && in_view.iter().any(Option::is_some));
        tally.stopped += u32::from(a.linear < 0.03);
        commanded += a.linear;
        reported += u64::from(seen);
        periods += 1;
        if trace && tally.periods % 50 == 1 {
            let gt = &f.ground_truth;
            let col = |s: &ColourSample| match (s.a > 0.0, is_target(s)) {
                (false, _) => "-".to_string(),
                (true, true) => format!("T{:.2}", s.intensity),
                (true, false) => format!("o{:.2}", s.intensity),
            };
            tally.trace.push(format!(
                "  t={:5.1} x={:5.2} y={:5.2} th={:5.2} target d={:4.2} bearing={:5.2} clearance={:4.2} us=[{:4.2},{:4.2}] colour=[{},{}] v={:4.2} w={:5.2}",
                now, f.pose.x, f.pose.y, f.pose.theta, gt.target_distance, gt.target_bearing,
                gt.obstacle_clearance, input.range[0], input.range[1],
                col(&input.colour[0]), col(&input.colour[1]), a.linear, a.angular
            ));
        }
        for e in session.apply(action_command(a))?.events {
            if let Event::Ended {
                outcome,
                episode,
                stats,
                ..
            } = e
            {
                path += stats.path_length;
                time += stats.elapsed;
                let n = f64::from(tally.periods.max(1));
                match outcome {
                    Outcome::Reached => {
                        outcomes[0] += 1;
                        reach_times.push(stats.elapsed);
                    }
                    other => {
                        outcomes[if other == Outcome::Collided { 1 } else { 2 }] += 1;
                        println!(
                            "episode {episode:3} {:9} target reported {:.2}, in view unreported {:.2}, stopped {:.2}, final distance {:.2} m",
                            other.as_str(),
                            f64::from(tally.reported) / n,
                            f64::from(tally.in_view_unreported) / n,
                            f64::from(tally.stopped) / n,
                            f.ground_truth.target_distance
                        );
                        for l in &tally.trace {
                            println!("{l}");
                        }
                    }
                }
                tally = EpisodeTally::default();
                last_reported = f64::NEG_INFINITY;
            }
        }
    }
    let within = |t: f64| reach_times.iter().filter(|&&x| x <= t).count();
    println!(
        "testing: {} episodes: reached {}, collided {}, timed out {}; reached within 30 / 60 / 120 s: {} / {} / {}",
        outcomes.iter().sum::<u32>(),
        outcomes[0],
        outcomes[1],
        outcomes[2],
        within(30.0),
        within(60.0),
        within(120.0)
    );
    println!(
        "mean speed {:.3} m/s (commanded {:.3}), target reported {:.2} of the time",
        path / time.max(f64::MIN_POSITIVE),
        commanded / periods.max(1) as f64,
        reported as f64 / periods.max(1) as f64
    );
    Ok(())
}
