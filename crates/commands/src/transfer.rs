//! `snn-nav transfer`: from one robot to another. For every ordered pair of
//! robot profiles (train on A, test on B) and every seed, in-process:
//!
//! - **frozen**: the network trained on A (the ground truth teaching, A's
//!   protocol) tested on B unchanged, through B's encoding and decoding;
//! - **fine-tuned**: that network trained on B for `--fine-tune-seconds`
//!   more, taught by the reward node's rule on B's sensors (no ground truth
//!   on a real robot), then tested;
//! - **from scratch**: a fresh network trained on B for B's budget, taught by
//!   the reward node alone, then tested (it does not depend on A);
//! - **Braitenberg for A**: the hand-wired vehicle with A's gains, encoding
//!   and decoding, tested on B as it is.
//!
//! Every cell is the mean ± 95 % CI over the seeds, on B's testing scenarios.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use serde::Serialize;
use snn_nav_brain::Brain;
use snn_nav_config::Configs;
use snn_nav_experiment::baselines::Braitenberg;
use snn_nav_experiment::stats::MeanCi;
use snn_nav_experiment::{BrainController, Rates, Setup, Teacher, run_experiment};
use snn_nav_spiking::Network;

use crate::sweep::{parallel, seeded};

/// Options of `snn-nav transfer`.
#[derive(Debug, Args)]
pub struct TransferArgs {
    /// Robot profiles; every ordered pair of them is run, each with itself
    /// included.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "turtlebot3_burger,epuck2,rosbot2"
    )]
    pub robots: Vec<String>,
    /// Number of independent training seeds.
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Simulated seconds of fine-tuning on the testing robot.
    #[arg(long, default_value_t = 300.0)]
    pub fine_tune_seconds: f64,
    /// Overrides `NODE:NAME:=VALUE` for every profile (e.g.
    /// `launcher:protocol.test.timeout:=300.0`).
    #[arg(short = 'p', long = "param")]
    pub params: Vec<String>,
    /// Write the per-seed rates as JSON here (atomically).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// What is compared on each pair.
const WAYS: [&str; 4] = ["frozen", "fine-tuned", "from scratch", "Braitenberg for A"];

/// One pair's per-seed rates, one list per way.
#[derive(Debug, Clone, Serialize)]
pub struct PairResult {
    /// Trained on.
    pub train: String,
    /// Tested on.
    pub test: String,
    /// Per way (in [`WAYS`] order), per seed.
    pub rates: Vec<Vec<Rates>>,
}

fn configs(robot: &str, params: &[String], k: u64) -> anyhow::Result<Configs> {
    let mut o = vec![format!("robot:={robot}")];
    o.extend_from_slice(params);
    let c = Configs::load(&[], &o).with_context(|| format!("robot profile {robot:?}"))?;
    Ok(seeded(&c, k))
}

fn taught_by_sensors(mut s: Setup, sim_seconds: Option<f64>) -> Setup {
    s.protocol.train.teacher = Teacher::Sensors;
    if let Some(t) = sim_seconds {
        s.protocol.train.sim_seconds = t;
    }
    s
}

/// Trains on `a` (ground truth, its protocol) and returns the network.
fn trained_on(a: &Configs) -> anyhow::Result<Network> {
    let mut s = a.setup();
    s.protocol.train.teacher = Teacher::GroundTruth;
    s.protocol.test.episodes = 1;
    let mut c = BrainController::new(a.brain.brain.clone(), a.launcher.seed, 0.0)?;
    run_experiment(&s, &mut c, true)?;
    Ok(c.brain().network().clone())
}

/// A's network driving B through B's encoding and decoding.
fn on(b: &Configs, net: &Network) -> anyhow::Result<BrainController> {
    let brain = Brain::with_network(b.brain.brain.clone(), net.clone(), b.launcher.seed)?;
    Ok(BrainController::from_brain(brain, "snn", 0.0))
}

/// The three ways that depend on A, for seed `k`, on every B.
fn from_a(
    a: &str,
    robots: &[String],
    args: &TransferArgs,
    k: u64,
) -> anyhow::Result<Vec<[Rates; 3]>> {
    let ca = configs(a, &args.params, k)?;
    let trained = trained_on(&ca)?;
    let mut out = Vec::new();
    for b in robots {
        let cb = configs(b, &args.params, k)?;
        let frozen = run_experiment(&cb.setup(), &mut on(&cb, &trained)?, false)?;
        let tune = taught_by_sensors(cb.setup(), Some(args.fine_tune_seconds));
        let tuned = run_experiment(&tune, &mut on(&cb, &trained)?, true)?;
        let mut vehicle = Braitenberg::new(
            ca.launcher.baselines.braitenberg.clone(),
            ca.brain.brain.encoding.clone(),
            ca.brain.brain.decoding.clone(),
            cb.launcher.seed,
        );
        let braitenberg = run_experiment(&cb.setup(), &mut vehicle, false)?;
        out.push([
            frozen.test.rates(),
            tuned.test.rates(),
            braitenberg.test.rates(),
        ]);
    }
    Ok(out)
}

/// Learned on B from scratch, taught by the reward node.
fn scratch(b: &str, args: &TransferArgs, k: u64) -> anyhow::Result<Rates> {
    let cb = configs(b, &args.params, k)?;
    let mut c = BrainController::new(cb.brain.brain.clone(), cb.launcher.seed, 0.0)?;
    Ok(
        run_experiment(&taught_by_sensors(cb.setup(), None), &mut c, true)?
            .test
            .rates(),
    )
}

/// Runs every pair and prints the table.
pub fn run(args: &TransferArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    anyhow::ensure!(args.seeds >= 1, "--seeds must be at least 1");
    anyhow::ensure!(
        args.fine_tune_seconds.is_finite() && args.fine_tune_seconds >= 0.0,
        "--fine-tune-seconds must be finite and >= 0, got {}",
        args.fine_tune_seconds
    );
    let robots = &args.robots;
    anyhow::ensure!(!robots.is_empty(), "--robots names no profile");
    if let Some(p) = args.params.iter().find(|p| {
        p.split_once(":=")
            .is_some_and(|(k, _)| k.trim().rsplit(':').next() == Some("robot"))
    }) {
        anyhow::bail!("-p {p}: the robots are --robots here, every ordered pair of them");
    }
    // Every profile and override checked before any run.
    for r in robots {
        configs(r, &args.params, 0)?;
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let n = robots.len() as u64;
    let units = n * args.seeds;
    // Unit u: robot u / seeds, seed u % seeds; each runs its A-side ways on
    // every B and its own from-scratch run as B.
    let results = parallel(units, jobs, |u| {
        let (r, k) = ((u / args.seeds) as usize, u % args.seeds);
        let a = from_a(&robots[r], robots, args, k)?;
        let s = scratch(&robots[r], args, k)?;
        anyhow::Ok((a, s))
    });
    let results = results.into_iter().collect::<anyhow::Result<Vec<_>>>()?;
    let at = |r: usize, k: u64| &results[r * args.seeds as usize + k as usize];
    let mut pairs = Vec::new();
    for (ia, a) in robots.iter().enumerate() {
        for (ib, b) in robots.iter().enumerate() {
            let mut rates = vec![Vec::new(); WAYS.len()];
            for k in 0..args.seeds {
                let [frozen, tuned, vehicle] = at(ia, k).0[ib];
                rates[0].push(frozen);
                rates[1].push(tuned);
                rates[2].push(at(ib, k).1);
                rates[3].push(vehicle);
            }
            pairs.push(PairResult {
                train: a.clone(),
                test: b.clone(),
                rates,
            });
        }
    }
    print_table(out, args, &pairs)?;
    if let Some(path) = &args.json {
        let bytes = serde_json::to_vec_pretty(&pairs)?;
        snn_nav_persist::write_atomic(path, &bytes)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

fn print_table(
    out: &mut dyn Write,
    args: &TransferArgs,
    pairs: &[PairResult],
) -> anyhow::Result<()> {
    writeln!(
        out,
        "reached % / collided %, mean ± 95 % CI over {} seeds, on B's testing scenarios; \
         fine-tuned: {} simulated s on B; fine-tuned and from scratch taught by the reward node's rule",
        args.seeds, args.fine_tune_seconds
    )?;
    writeln!(out, "| train A → test B | {} |", WAYS.join(" | "))?;
    writeln!(out, "|---|{}", "---|".repeat(WAYS.len()))?;
    for p in pairs {
        let cells: Vec<String> = p
            .rates
            .iter()
            .map(|r| {
                let m = |f: fn(&Rates) -> f64| MeanCi::of(r.iter().map(f));
                let (reached, collided) = (m(|x| 100.0 * x.reached), m(|x| 100.0 * x.collided));
                format!(
                    "{:.1} ± {:.1} / {:.1} ± {:.1}",
                    reached.mean,
                    ci(reached),
                    collided.mean,
                    ci(collided),
                )
            })
            .collect();
        writeln!(out, "| {} → {} | {} |", p.train, p.test, cells.join(" | "))?;
    }
    Ok(())
}

/// The CI half-width, 0 when one seed gives none.
fn ci(m: MeanCi) -> f64 {
    if m.ci95.is_finite() { m.ci95 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(robots: &[&str]) -> TransferArgs {
        TransferArgs {
            robots: robots.iter().map(|s| s.to_string()).collect(),
            seeds: 2,
            jobs: Some(2),
            fine_tune_seconds: 5.0,
            params: [
                "launcher:protocol.train.sim_seconds:=10.0",
                "launcher:protocol.test.episodes:=2",
                "launcher:protocol.test.timeout:=5.0",
                "launcher:protocol.record.raster_seconds:=0.0",
            ]
            .map(String::from)
            .into(),
            json: None,
        }
    }

    #[test]
    fn every_pair_every_way_every_seed() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = args(&["turtlebot3_burger", "epuck2"]);
        a.json = Some(dir.path().join("transfer.json"));
        let mut out = Vec::new();
        run(&a, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        for pair in [
            "turtlebot3_burger → turtlebot3_burger",
            "turtlebot3_burger → epuck2",
            "epuck2 → turtlebot3_burger",
            "epuck2 → epuck2",
        ] {
            assert!(text.contains(&format!("| {pair} |")), "{text}");
        }
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("transfer.json")).unwrap())
                .unwrap();
        let pairs = json.as_array().unwrap();
        assert_eq!(pairs.len(), 4);
        for p in pairs {
            let ways = p["rates"].as_array().unwrap();
            assert_eq!(ways.len(), WAYS.len());
            assert!(ways.iter().all(|w| w.as_array().unwrap().len() == 2));
        }
    }

    #[test]
    fn a_network_moved_to_another_robot_keeps_its_weights_until_tuned() {
        let a = configs("turtlebot3_burger", &args(&[]).params, 0).unwrap();
        let b = configs("epuck2", &args(&[]).params, 0).unwrap();
        let trained = trained_on(&a).unwrap();
        let w = on(&a, &trained).unwrap().brain().group_weights();
        let mut frozen = on(&b, &trained).unwrap();
        run_experiment(&b.setup(), &mut frozen, false).unwrap();
        assert_eq!(frozen.brain().group_weights(), w);
        let mut tuned = on(&b, &trained).unwrap();
        let s = taught_by_sensors(b.setup(), Some(5.0));
        run_experiment(&s, &mut tuned, true).unwrap();
        assert_ne!(tuned.brain().group_weights(), w);
        // Through B's decoding: the epuck2's speed, not the Burger's.
        assert_eq!(
            frozen.brain().config().decoding.base_speed,
            b.brain.brain.decoding.base_speed
        );
    }

    #[test]
    fn the_robots_are_not_a_parameter_here() {
        let mut a = args(&["epuck2"]);
        a.params.push("robot:=rosbot2".into());
        let e = run(&a, &mut Vec::new()).unwrap_err().to_string();
        assert!(e.contains("--robots"), "{e}");
    }

    #[test]
    fn an_unknown_profile_is_named_before_any_run() {
        let e = run(&args(&["turtlebot3_burger", "roomba"]), &mut Vec::new()).unwrap_err();
        assert!(format!("{e:#}").contains("roomba"), "{e:#}");
    }
}
