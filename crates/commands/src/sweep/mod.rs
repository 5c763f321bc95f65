//! `snn-nav sweep`: the in-process experiment over many independent
//! training seeds, in parallel across cores, reported as mean and 95 %
//! confidence interval. Every seed tests on the same scenarios.
//!
//! A study is the grid of settings (`--grid`, [`grid`]) × the seeds, each
//! run with the baselines if asked. It can be split over machines:
//! `--shard K/N --out FILE` runs one share and writes it with the study's
//! definition, `--merge FILE...` checks and combines the shares into the
//! table and JSON of the whole study ([`study`]).

pub mod grid;
pub mod study;
#[cfg(test)]
mod tests;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context;
use clap::Args;
use serde::Serialize;
use snn_nav_experiment::baselines::run_baselines;
use snn_nav_experiment::stats::MeanCi;
use snn_nav_experiment::{BrainController, ExperimentResult, Rates, run_experiment};

use snn_nav_config::Configs;

use self::grid::GridAxis;
use self::study::{RunResults, SHARD_FORMAT, SHARD_FORMAT_VERSION, Shard, ShardFile, Study};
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
    /// Write the per-seed results as JSON here (with --grid: one entry per
    /// setting, `{"setting": [its -p overrides], "results": [per seed]}`).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// One axis of a grid of settings, `NODE:NAME=V1,V2,...` (repeatable):
    /// the study runs every combination of the axes' values (the first
    /// axis varying slowest) with every seed, and prints one block per
    /// setting. Values are typed as -p types them; a list or table value
    /// is written in brackets (`NAME=[1, 2],[3, 4]`).
    #[arg(long, value_name = "NODE:NAME=V1,V2,...")]
    pub grid: Vec<GridAxis>,
    /// Run only the K-th of N shares of the study, K from 1 to N: run i
    /// (seed i mod seeds of setting i / seeds) belongs to shard
    /// (i mod N) + 1. Writes the share to --out for --merge.
    #[arg(long, value_name = "K/N", requires = "out", conflicts_with = "json")]
    pub shard: Option<Shard>,
    /// With --shard: the shard file to write (atomically): the study's
    /// whole definition and this share's results.
    #[arg(long, value_name = "FILE", requires = "shard")]
    pub out: Option<PathBuf>,
    /// Combine the shard files of one study (every shard once, in any
    /// order) into the table and --json of the whole study, as one
    /// unsharded run prints and writes them. Refuses shards of other
    /// studies or of another build, and duplicated or missing shards.
    #[arg(
        long,
        num_args = 1..,
        value_name = "FILE",
        conflicts_with_all = ["seeds", "jobs", "params_files", "params", "baselines", "grid", "shard"]
    )]
    pub merge: Vec<PathBuf>,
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

/// One run: seed `k` of the setting whose parameters are `base`.
fn run_one(base: &Configs, k: u64, baselines: bool) -> anyhow::Result<Vec<ExperimentResult>> {
    let c = seeded(base, k);
    let setup = c.setup();
    let mut brain = BrainController::new(
        c.brain.brain.clone(),
        c.launcher.seed,
        c.launcher.protocol.record.raster_seconds,
    )?;
    let mut all = vec![run_experiment(&setup, &mut brain, true)?];
    if baselines {
        all.extend(run_baselines(
            &setup,
            &c.brain.brain,
            &c.launcher.baselines,
            c.launcher.seed,
        )?);
    }
    Ok(all)
}

/// Runs the command: the whole study, one shard of it, or a merge of
/// shards.
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    if !args.merge.is_empty() {
        let merged = study::merge(&args.merge)?;
        let configs = merged.study.all_configs()?;
        report(
            out,
            &merged.study,
            &configs,
            &merged.runs,
            args.verbose,
            args.json.as_deref(),
        )?;
        writeln!(
            out,
            "(merged {} shards; {:.0} s wall in the shards)",
            args.merge.len(),
            merged.wall_seconds
        )?;
        return Ok(());
    }
    let study = Study::new(
        &args.params_files,
        &args.params,
        &args.grid,
        args.seeds,
        args.baselines,
    )?;
    let configs = study.all_configs()?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let t0 = std::time::Instant::now();
    let total = study.runs();
    let seeds = study.seeds;
    let runs: Vec<u64> = args
        .shard
        .map_or_else(|| (0..total).collect(), |s| s.runs(total));
    let results: Vec<anyhow::Result<Vec<ExperimentResult>>> =
        parallel(runs.len() as u64, jobs, |j| {
            let i = runs[j as usize];
            run_one(&configs[(i / seeds) as usize], i % seeds, args.baselines)
        });
    let results: Vec<Vec<ExperimentResult>> = results.into_iter().collect::<anyhow::Result<_>>()?;
    let wall = t0.elapsed().as_secs_f64();
    let Some(shard) = args.shard else {
        report(
            out,
            &study,
            &configs,
            &results,
            args.verbose,
            args.json.as_deref(),
        )?;
        writeln!(out, "({wall:.0} s wall, {jobs} jobs)")?;
        return Ok(());
    };
    let path = args.out.as_ref().context("--shard needs --out FILE")?;
    let settings = study.settings();
    let runs: Vec<RunResults> = runs
        .iter()
        .zip(results)
        .map(|(&i, results)| RunResults {
            run: i,
            setting: (i / seeds) as usize,
            seed: i % seeds,
            results,
        })
        .collect();
    if args.verbose {
        report::header(out)?;
        for r in &runs {
            let label = grid::label(&settings[r.setting]);
            for e in &r.results {
                let name = if label.is_empty() {
                    format!("{} #{}", e.controller, r.seed)
                } else {
                    format!("{} #{} {label}", e.controller, r.seed)
                };
                if !e.train.episodes.is_empty() {
                    report::row(out, "train", &name, &e.train.rates())?;
                }
                report::row(out, "test", &name, &e.test.rates())?;
            }
        }
    }
    let n = runs.len();
    ShardFile {
        format: SHARD_FORMAT.into(),
        format_version: SHARD_FORMAT_VERSION,
        study,
        shard,
        wall_seconds: wall,
        jobs,
        runs,
    }
    .write(path)?;
    writeln!(
        out,
        "shard {shard}: {n} of the study's {total} runs ({} settings x {seeds} seeds), written to {}",
        settings.len(),
        path.display()
    )?;
    writeln!(out, "({wall:.0} s wall, {jobs} jobs)")?;
    Ok(())
}

/// One setting's results in the JSON of a grid study.
#[derive(Serialize)]
struct SettingJson<'a> {
    setting: &'a [String],
    results: &'a [Vec<ExperimentResult>],
}

/// The table of a whole study (one block per setting, titled when there is
/// a grid) and its JSON: `runs[i]` is run `i`'s results.
fn report(
    out: &mut dyn Write,
    study: &Study,
    configs: &[Configs],
    runs: &[Vec<ExperimentResult>],
    verbose: bool,
    json: Option<&Path>,
) -> anyhow::Result<()> {
    let settings = study.settings();
    let seeds = study.seeds as usize;
    let blocks: Vec<&[Vec<ExperimentResult>]> = (0..settings.len())
        .map(|s| &runs[s * seeds..(s + 1) * seeds])
        .collect();
    for (s, setting) in settings.iter().enumerate() {
        if !study.grid.is_empty() {
            writeln!(
                out,
                "setting {}/{}: {}",
                s + 1,
                settings.len(),
                grid::label(setting)
            )?;
        }
        block(out, &configs[s], blocks[s], verbose)?;
    }
    if let Some(path) = json {
        let bytes = if study.grid.is_empty() {
            serde_json::to_vec(&runs)?
        } else {
            let v: Vec<SettingJson> = settings
                .iter()
                .zip(&blocks)
                .map(|(setting, results)| SettingJson { setting, results })
                .collect();
            serde_json::to_vec(&v)?
        };
        snn_nav_persist::write_atomic(path, &bytes)?;
    }
    Ok(())
}

/// One setting's table: every seed's rows if `verbose`, then mean ± CI
/// per controller and phase.
fn block(
    out: &mut dyn Write,
    base: &Configs,
    results: &[Vec<ExperimentResult>],
    verbose: bool,
) -> anyhow::Result<()> {
    if verbose {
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
    Ok(())
}
