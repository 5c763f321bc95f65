//! What each teacher says during one training run (a diagnosis aid, see
//! docs/experiments.md, "Learning from the reward node"):
//! `cargo run --release -p snn-nav-experiment --example teacher_events --
//! [NODE:NAME:=VALUE ...]` with the experiment's overrides (for instance
//! `robot:=epuck2 launcher:protocol.train.teacher:=sensors`).
//!
//! It trains the brain as `snn-nav experiment` does and, beside the reward
//! the brain is given, judges every period with the reward node's rule on
//! the same readings. It prints, per cause of that rule, how often it fired
//! and what it summed to; the reward the brain got, split by sign and by
//! whether the target was in view; the target intensities (smaller side)
//! at each reward for reaching; the group weights at the end, and how much
//! of their change came in the periods with the target in view and how
//! much out of it.

use snn_nav_brain::{Action, Phase, SensorInput};
use snn_nav_config::launcher::Configs;
use snn_nav_experiment::{BrainController, Controller, ExperimentError, run_experiment};
use snn_nav_reward::{Cause, SensorJudge, SensorView};

struct Tally {
    inner: BrainController,
    judge: SensorJudge,
    target: [f32; 3],
    tolerance: f32,
    causes: Vec<(Cause, u64, f64)>,
    /// Reward given: (positive, negative) with the target seen, then unseen.
    given: [[f64; 2]; 2],
    reach_intensity: Vec<f32>,
    /// The largest smaller-side and summed target intensity over the last
    /// second, at each reward for reaching.
    reach_recent: Vec<(f32, f32)>,
    recent: std::collections::VecDeque<[f32; 2]>,
    training: bool,
    /// Training periods with the target seen by no side, one side, both.
    views: [u64; 3],
    /// The group mean weights before this period's step, and their summed
    /// change over the periods with the target in view (0) and out of it (1).
    last: Option<snn_nav_experiment::GroupMeans>,
    drift: [Vec<f64>; 2],
    /// Summed target intensity over the readings that saw it, and their count.
    intensity: (f64, u64),
    /// Periods since the target came into view (0 while out of view).
    in_view: u32,
    /// Per bin of time in view: summed dopamine x mean target eligibility,
    /// summed dopamine, summed eligibility, periods.
    bins: [[f64; 4]; 5],
}

impl Tally {
    /// What the reward node's rule and the readings say of a training
    /// period, before the brain acts on it; returns the period's row of
    /// [`Tally::drift`] (0: the target in view, 1: not).
    fn tally_readings(&mut self, input: &SensorInput, reward: f32, target_reached: bool) -> usize {
        let view = SensorView {
            range: input.range,
            colour: input.colour.map(|c| [c.r, c.g, c.b, c.a]),
            intensity: input.colour.map(|c| c.intensity),
        };
        let v = self.judge.judge(&view);
        if v.cause != Cause::None {
            match self.causes.iter_mut().find(|(c, _, _)| *c == v.cause) {
                Some(e) => {
                    e.1 += 1;
                    e.2 += v.value;
                }
                None => self.causes.push((v.cause, 1, v.value)),
            }
        }
        let seen = self.seen(input);
        for i in seen.into_iter().filter(|&i| i > 0.0) {
            self.intensity.0 += f64::from(i);
            self.intensity.1 += 1;
        }
        self.views[usize::from(seen[0] > 0.0) + usize::from(seen[1] > 0.0)] += 1;
        let row = usize::from(seen[0] <= 0.0 && seen[1] <= 0.0);
        let col = usize::from(reward < 0.0);
        self.given[row][col] += f64::from(reward);
        self.recent.push_back(seen);
        if self.recent.len() > 100 {
            self.recent.pop_front();
        }
        if target_reached {
            self.reach_intensity.push(seen[0].min(seen[1]));
            let m = self
                .recent
                .iter()
                .map(|s| s[0].min(s[1]))
                .fold(0.0, f32::max);
            let sum = self.recent.iter().map(|s| s[0] + s[1]).fold(0.0, f32::max);
            self.reach_recent.push((m, sum));
        }
        row
    }

    /// What the brain's step of that period did to the weights, and the
    /// dopamine and target eligibility it left, under the period's `row`.
    fn tally_learning(&mut self, row: usize) {
        let now = self.inner.group_weights();
        if let (Some(before), Some(now)) = (&self.last, &now) {
            let d = &mut self.drift[row];
            d.resize(now.len(), 0.0);
            for (k, (b, n)) in before.iter().zip(now).enumerate() {
                d[k] += n.2 - b.2;
            }
        }
        self.last = now;
        self.in_view = if row == 0 { self.in_view + 1 } else { 0 };
        if self.in_view > 0 {
            let m = self.target_eligibility();
            let da = self.inner.brain().network().dopamine();
            let bin = match self.in_view {
                1..=5 => 0,
                6..=20 => 1,
                21..=50 => 2,
                51..=100 => 3,
                _ => 4,
            };
            let b = &mut self.bins[bin];
            b[0] += da * m;
            b[1] += da;
            b[2] += m;
            b[3] += 1.0;
        }
    }

    /// The mean eligibility of the synapses from the two target groups
    /// (every projection out of them).
    fn target_eligibility(&self) -> f64 {
        let brain = self.inner.brain();
        let net = brain.network();
        let names = &brain.config().groups;
        let rows: Vec<_> = [&names.target_left, &names.target_right]
            .map(|n| {
                net.group(n)
                    .and_then(|g| net.group_info(g))
                    .expect("the target groups")
            })
            .into_iter()
            .collect();
        let (mut sum, mut count) = (0.0, 0usize);
        for (name, pc) in &net.config().projections {
            let Some(pre) = net.population(&pc.pre) else {
                continue;
            };
            let n_post = net
                .population_info(net.population(&pc.post).expect("post"))
                .expect("post")
                .1;
            let e = net
                .eligibility(net.projection(name).expect("the projection"))
                .expect("eligibility");
            for g in rows.iter().filter(|g| g.population == pre) {
                for i in g.range() {
                    sum += e[i * n_post..][..n_post].iter().sum::<f64>();
                    count += n_post;
                }
            }
        }
        sum / count.max(1) as f64
    }

    fn seen(&self, input: &SensorInput) -> [f32; 2] {
        input.colour.map(|c| {
            let close = (c.r - self.target[0]).abs() <= self.tolerance
                && (c.g - self.target[1]).abs() <= self.tolerance
                && (c.b - self.target[2]).abs() <= self.tolerance
                && c.a > 0.0;
            if close { c.intensity } else { 0.0 }
        })
    }
}

impl Controller for Tally {
    fn name(&self) -> String {
        self.inner.name()
    }
    fn set_phase(&mut self, phase: Phase) -> Result<(), ExperimentError> {
        self.training = phase == Phase::Train;
        self.inner.set_phase(phase)
    }
    fn act(
        &mut self,
        input: &SensorInput,
        reward: f32,
        target_reached: bool,
    ) -> Result<Action, ExperimentError> {
        let row = self
            .training
            .then(|| self.tally_readings(input, reward, target_reached));
        let action = self.inner.act(input, reward, target_reached)?;
        if let Some(row) = row {
            self.tally_learning(row);
        }
        Ok(action)
    }
    fn hold_periods(&self) -> u32 {
        self.inner.hold_periods()
    }
    fn group_weights(&mut self) -> Option<snn_nav_experiment::GroupMeans> {
        self.inner.group_weights()
    }
}

fn main() {
    let overrides: Vec<String> = std::env::args().skip(1).collect();
    let c = Configs::load(&[], &overrides).expect("the configuration");
    let mut setup = c.setup();
    setup.protocol.test.episodes = 50;
    let rule = c.reward.rule.clone();
    let mut t = Tally {
        inner: BrainController::new(c.brain.brain.clone(), c.launcher.seed, 0.0).unwrap(),
        judge: SensorJudge::new(rule.clone()).unwrap(),
        target: [
            rule.target_colour.r,
            rule.target_colour.g,
            rule.target_colour.b,
        ],
        tolerance: rule.colour_tolerance,
        causes: Vec::new(),
        given: [[0.0; 2]; 2],
        reach_intensity: Vec::new(),
        reach_recent: Vec::new(),
        recent: Default::default(),
        training: false,
        views: [0; 3],
        last: None,
        drift: [Vec::new(), Vec::new()],
        intensity: (0.0, 0),
        in_view: 0,
        bins: [[0.0; 4]; 5],
    };
    let r = run_experiment(&setup, &mut t, true).unwrap();
    let rates = |p: &snn_nav_experiment::PhaseResult| {
        let r = p.rates();
        format!(
            "{} episodes, reached {:.1} %, collided {:.1} %",
            p.episodes.len(),
            100.0 * r.reached,
            100.0 * r.collided
        )
    };
    println!("teacher {:?}", setup.protocol.train.teacher);
    println!("train: {}", rates(&r.train));
    println!("test:  {}", rates(&r.test));
    println!("the reward node's rule on the training readings:");
    for (cause, n, sum) in &t.causes {
        println!("  {cause:?}: {n} periods, sum {sum:+.2}");
    }
    println!(
        "periods with the target seen by no, one, both sides: {:?}",
        t.views
    );
    println!(
        "mean target intensity of the readings that saw it: {:.3}",
        t.intensity.0 / t.intensity.1.max(1) as f64
    );
    let g = t.given;
    println!(
        "reward given: target in view {:+.2} / {:+.2}, out of view {:+.2} / {:+.2} (positive / negative)",
        g[0][0], g[0][1], g[1][0], g[1][1]
    );
    for (b, label) in t
        .bins
        .iter()
        .zip(["0-50 ms", "50-200 ms", "0.2-0.5 s", "0.5-1 s", "> 1 s"])
    {
        let n = b[3].max(1.0);
        println!(
            "in view {label}: {} periods, sum DA x e {:+.3}, mean DA {:+.4}, mean e {:+.3}",
            b[3],
            b[0],
            b[1] / n,
            b[2] / n
        );
    }
    let mut ri = t.reach_intensity.clone();
    ri.sort_by(f32::total_cmp);
    if !ri.is_empty() {
        println!(
            "target intensity (smaller side) at the {} rewards for reaching: min {:.3}, median {:.3}, max {:.3}",
            ri.len(),
            ri[0],
            ri[ri.len() / 2],
            ri[ri.len() - 1]
        );
    }
    let mut m: Vec<f32> = t.reach_recent.iter().map(|x| x.0).collect();
    let mut sum: Vec<f32> = t.reach_recent.iter().map(|x| x.1).collect();
    m.sort_by(f32::total_cmp);
    sum.sort_by(f32::total_cmp);
    if !m.is_empty() {
        let q = |v: &[f32]| {
            format!(
                "min {:.3}, median {:.3}, max {:.3}",
                v[0],
                v[v.len() / 2],
                v[v.len() - 1]
            )
        };
        println!(
            "over the second before each: largest smaller side {}; largest sum {}",
            q(&m),
            q(&sum)
        );
    }
    if let Some(w) = r.train.weights.last() {
        let s: Vec<String> = w
            .groups
            .iter()
            .map(|(a, b, v)| format!("{a}>{b} {v:.2}"))
            .collect();
        println!("weights: {}", s.join(", "));
        for (row, label) in ["in view", "out of view"].iter().enumerate() {
            let s: Vec<String> = w
                .groups
                .iter()
                .zip(&t.drift[row])
                .map(|((a, b, _), d)| format!("{a}>{b} {d:+.2}"))
                .collect();
            println!("weight change, target {label}: {}", s.join(", "));
        }
    }
}
