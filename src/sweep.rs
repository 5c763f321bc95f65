//! `snn-nav sweep`: the in-process experiment over many independent
//! training seeds, in parallel across cores, reported as mean and 95 %
//! confidence interval. Every seed tests on the same scenarios.

use std::io::Write;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::Args;
use snn_nav_experiment::stats::MeanCi;
use snn_nav_experiment::{BrainController, ExperimentResult, Rates, run_experiment};

use snn_nav_launcher::{Configs, report};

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
    let results: Vec<anyhow::Result<ExperimentResult>> = parallel(args.seeds, jobs, |k| {
        let c = seeded(&base, k);
        let mut brain = BrainController::new(
            c.brain.brain_config(),
            c.launcher.seed,
            c.launcher.protocol.record.raster_seconds,
        )?;
        Ok(run_experiment(&c.setup(), &mut brain, true)?)
    });
    let results: Vec<ExperimentResult> = results.into_iter().collect::<anyhow::Result<_>>()?;
    if args.verbose {
        report::header(out)?;
        for (k, r) in results.iter().enumerate() {
            report::row(out, "train", &format!("seed {k}"), &r.train.rates())?;
            report::row(out, "test", &format!("seed {k}"), &r.test.rates())?;
        }
    }
    for phase in ["train", "test"] {
        let rates: Vec<Rates> = results
            .iter()
            .map(|r| {
                if phase == "train" {
                    r.train.rates()
                } else {
                    r.test.rates()
                }
            })
            .collect();
        let [reached, collided, timed_out, t, path] = summary(&rates);
        writeln!(
            out,
            "snn {phase:<5} over {} seeds: reached {reached} %, collided {collided} %, timed out {timed_out} %, time to target {t} s, path/d {path}",
            rates.len()
        )?;
    }
    writeln!(
        out,
        "({:.0} s wall, {jobs} jobs)",
        t0.elapsed().as_secs_f64()
    )?;
    Ok(())
}
