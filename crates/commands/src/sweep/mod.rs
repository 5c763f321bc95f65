//! `snn-nav sweep`: the in-process experiment over many independent
//! training seeds, in parallel across cores, reported as mean and 95 %
//! confidence interval. Every seed tests on the same scenarios.

use std::io::Write;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::Args;
use snn_nav_experiment::baselines::run_baselines;
use snn_nav_experiment::stats::MeanCi;
use snn_nav_experiment::{BrainController, ExperimentResult, Rates, run_experiment};

use snn_nav_config::Configs;

use crate::report;

/// Options of `snn-nav sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Number of independent training seeds.
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Extra parameter files.
    #[arg(long = "params-file")]
    pub params_files: Vec<String>,
    /// Overrides `NODE:NAME:=VALUE`.
    #[arg(short = 'p', long = "param")]
    pub params: Vec<String>,
    /// Print every seed's row too.
    #[arg(long)]
    pub verbose: bool,
    /// Also run the baselines (no learning, Braitenberg, Q-learning) on the
    /// same scenarios.
    #[arg(long)]
    pub baselines: bool,
    /// Write the per-seed results as JSON here.
    #[arg(long)]
    pub json: Option<std::path::PathBuf>,
}

/// Seed `k`'s configs: the brain seed and the training scenarios change,
/// the test scenarios do not.
pub fn seeded(base: &Configs, k: u64) -> Configs {
    let mut c = base.clone();
    c.launcher.seed = base.launcher.seed.wrapping_add(k);
    c.launcher.protocol.train.scenario_seed = base
        .launcher
        .protocol
        .train
        .scenario_seed
        .wrapping_add(1000 * k);
    c
}

/// Runs `f` for seeds `0..n` on `jobs` threads, results in seed order.
pub fn parallel<T: Send>(n: u64, jobs: usize, f: impl Fn(u64) -> T + Sync) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<(u64, T)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1) {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed) as u64;
                    if k >= n {
                        break;
                    }
                    let r = f(k);
                    out.lock()
                        .expect("no worker panics while holding it")
                        .push((k, r));
                }
            });
        }
    });
    let mut v = out.into_inner().expect("workers joined");
    v.sort_by_key(|(k, _)| *k);
    v.into_iter().map(|(_, r)| r).collect()
}

/// Mean ± CI of each rate over runs.
pub fn summary(rates: &[Rates]) -> [MeanCi; 5] {
    let m = |f: fn(&Rates) -> f64| MeanCi::of(rates.iter().map(f));
    [
        m(|r| 100.0 * r.reached),
        m(|r| 100.0 * r.collided),
        m(|r| 100.0 * r.timed_out),
        m(|r| r.mean_time_to_target),
        m(|r| r.path_ratio),
    ]
}

/// Runs the command.
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let base = Configs::load(&args.params_files, &args.params)?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let t0 = std::time::Instant::now();
    let results: Vec<anyhow::Result<Vec<ExperimentResult>>> = parallel(args.seeds, jobs, |k| {
        let c = seeded(&base, k);
        let setup = c.setup();
        let mut brain = BrainController::new(
            c.brain.brain.clone(),
            c.launcher.seed,
            c.launcher.protocol.record.raster_seconds,
        )?;
        let mut all = vec![run_experiment(&setup, &mut brain, true)?];
        if args.baselines {
            all.extend(run_baselines(
                &setup,
                &c.brain.brain,
                &c.launcher.baselines,
                c.launcher.seed,
            )?);
        }
        Ok(all)
    });
    let results: Vec<Vec<ExperimentResult>> = results.into_iter().collect::<anyhow::Result<_>>()?;
    if args.verbose {
        report::header(out)?;
        for (k, rs) in results.iter().enumerate() {
            for r in rs {
                let name = format!("{} #{k}", r.controller);
                if !r.train.episodes.is_empty() {
                    report::row(out, "train", &name, &r.train.rates())?;
                }
                report::row(out, "test", &name, &r.test.rates())?;
            }
        }
    }
    writeln!(
        out,
        "mean ± 95 % CI over {} training seeds, {} obstacles, test on the same {} scenarios (testing episodes of at most {} s):",
        results.len(),
        base.launcher.obstacles,
        base.launcher.protocol.test.episodes,
        base.launcher
            .protocol
            .test
            .timeout_in(base.sim.world.episode.timeout)
    )?;
    let n = results.first().map_or(0, Vec::len);
    for i in 0..n {
        let name = results[0][i].controller.clone();
        for phase in ["train", "test"] {
            let rates: Vec<Rates> = results
                .iter()
                .map(|rs| &rs[i])
                .filter(|r| phase == "test" || !r.train.episodes.is_empty())
                .map(|r| {
                    if phase == "train" {
                        r.train.rates()
                    } else {
                        r.test.rates()
                    }
                })
                .collect();
            if rates.is_empty() {
                continue;
            }
            let [reached, collided, timed_out, t, path] = summary(&rates);
            writeln!(
                out,
                "  {name:<16} {phase:<5} reached {reached} %, collided {collided} %, timed out {timed_out} %, time to target {t} s, path/d {path}"
            )?;
        }
    }
    if let Some(path) = &args.json {
        snn_nav_persist::write_atomic(path, &serde_json::to_vec(&results)?)?;
    }
    writeln!(
        out,
        "({:.0} s wall, {jobs} jobs)",
        t0.elapsed().as_secs_f64()
    )?;
    Ok(())
}
