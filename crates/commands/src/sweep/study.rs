//! A study: the grid of settings × seeds (× baselines) that `snn-nav sweep`
//! runs, its shares (`--shard K/N`), and the shard files that
//! `--merge` combines.
//!
//! Run `i` of a study is seed `i % seeds` of setting `i / seeds`; shard
//! `K/N` (K counted from 1) holds the runs with `i % N == K - 1`, so every
//! shard gets a like mix of settings. A shard file records the whole study
//! definition (the program's version, a fingerprint of its shipped
//! parameter files, the text of every `--params-file`, the `-p` overrides,
//! the grid, the seeds, the baselines flag), so that shards of different
//! studies, and duplicated or missing shards, are refused when merged.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};
use snn_nav_config::file::ParamError;
use snn_nav_config::{ConfigError, Configs, ParamFile, shipped};
use snn_nav_experiment::ExperimentResult;

use super::grid::{self, GridAxis};

/// What the shard files say they are.
pub const SHARD_FORMAT: &str = "snn-nav sweep shard";
/// The shard file format this build writes and reads.
pub const SHARD_FORMAT_VERSION: u32 = 1;

/// A parameter file of the study, kept whole.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StudyFile {
    /// The path it was read from (for messages).
    pub path: String,
    /// Its text.
    pub text: String,
}

/// Everything that decides a study's results.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Study {
    /// The program and its version (`snn-nav 0.1.0`).
    pub program: String,
    /// A fingerprint of the shipped parameter files built into it.
    pub shipped: String,
    /// `--params-file`, in order.
    pub params_files: Vec<StudyFile>,
    /// `-p`, in order.
    pub params: Vec<String>,
    /// `--grid`, in order (empty: one setting).
    pub grid: Vec<GridAxis>,
    /// Training seeds per setting.
    pub seeds: u64,
    /// Whether each run also runs the baselines.
    pub baselines: bool,
}

/// This build's program name and version.
pub fn program() -> String {
    format!("snn-nav {}", env!("CARGO_PKG_VERSION"))
}

/// FNV-1a (64 bit) over the shipped parameter files, as hex.
pub fn shipped_fingerprint() -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for text in [
        shipped::SIMULATOR,
        shipped::BRAIN,
        shipped::REWARD,
        shipped::EXPERIMENT,
    ] {
        for b in text.bytes().chain([0]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("fnv1a64:{h:016x}")
}

impl Study {
    /// The study of these options, read and checked before anything runs:
    /// every parameter file read, no parameter both swept and set by `-p`
    /// or swept twice, every grid value typed as `-p` would type it.
    pub fn new(
        params_files: &[String],
        params: &[String],
        grid: &[GridAxis],
        seeds: u64,
        baselines: bool,
    ) -> anyhow::Result<Self> {
        let params_files = params_files
            .iter()
            .map(|p| {
                let text = std::fs::read_to_string(p).map_err(|e| {
                    ConfigError::from(ParamError::Layout {
                        source_name: p.clone(),
                        message: format!("cannot read the file: {e}"),
                    })
                })?;
                Ok(StudyFile {
                    path: p.clone(),
                    text,
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        for (i, axis) in grid.iter().enumerate() {
            let param = axis.param();
            if grid[..i].iter().any(|a| a.param() == param) {
                bail!(
                    "--grid {param}: the parameter has two grid axes; give all its values in one"
                );
            }
            if let Some(p) = params
                .iter()
                .find(|p| p.split_once(":=").is_some_and(|(n, _)| n.trim() == param))
            {
                bail!("--grid {param}: also set by -p {p}; drop one of them");
            }
        }
        let study = Self {
            program: program(),
            shipped: shipped_fingerprint(),
            params_files,
            params: params.to_vec(),
            grid: grid.to_vec(),
            seeds,
            baselines,
        };
        study.check()?;
        Ok(study)
    }

    /// Loads the parameters with each grid value alone, so that an error
    /// names the axis and the value ([`Self::all_configs`] then loads each
    /// setting).
    fn check(&self) -> anyhow::Result<()> {
        let files = self.files()?;
        for axis in &self.grid {
            for (i, v) in axis.values.iter().enumerate() {
                let mut o = self.params.clone();
                o.push(axis.override_for(i));
                Configs::from_files(&files, &o)
                    .with_context(|| format!("--grid {}: value {v:?}", axis.param()))?;
            }
        }
        Ok(())
    }

    fn files(&self) -> anyhow::Result<Vec<ParamFile>> {
        self.params_files
            .iter()
            .map(|f| Ok(ParamFile::parse(&f.text, &f.path).map_err(ConfigError::from)?))
            .collect()
    }

    /// The grid's settings, each as its `-p` overrides (see
    /// [`grid::settings`]).
    pub fn settings(&self) -> Vec<Vec<String>> {
        grid::settings(&self.grid)
    }

    /// Setting `s`'s parameters: the study's files and overrides, then the
    /// setting's.
    pub fn configs(&self, s: usize) -> anyhow::Result<Configs> {
        let setting = &self.settings()[s];
        let mut o = self.params.clone();
        o.extend(setting.iter().cloned());
        Configs::from_files(&self.files()?, &o).with_context(|| {
            if setting.is_empty() {
                "the sweep's parameters".to_owned()
            } else {
                format!("--grid setting {}", grid::label(setting))
            }
        })
    }

    /// Every setting's parameters, in setting order (the first error
    /// names its setting).
    pub fn all_configs(&self) -> anyhow::Result<Vec<Configs>> {
        (0..self.settings().len())
            .map(|s| self.configs(s))
            .collect()
    }

    /// Runs in the study: settings × seeds.
    pub fn runs(&self) -> u64 {
        self.settings().len() as u64 * self.seeds
    }

    /// The fields in which `other` differs from this study, each as
    /// `` `field`: this vs other `` (long values shortened).
    pub fn differences(&self, other: &Study) -> Vec<String> {
        let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
            (serde_json::to_value(self), serde_json::to_value(other))
        else {
            return vec!["(not comparable)".into()];
        };
        a.iter()
            .filter(|(k, v)| b.get(*k) != Some(*v))
            .map(|(k, v)| {
                let w = b.get(k).map_or("nothing".into(), short);
                format!("`{k}`: {} vs {w}", short(v))
            })
            .collect()
    }
}

/// A JSON value in at most 120 characters.
fn short(v: &serde_json::Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 120 {
        format!("{}...", s.chars().take(117).collect::<String>())
    } else {
        s
    }
}

/// `--shard K/N`: the K-th of N shares of a study, K counted from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, from 1 to `count`.
    pub index: u64,
    /// N, at least 1.
    pub count: u64,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(spec: &str) -> Result<Self, String> {
        let usage =
            "expected K/N with 1 <= K <= N, e.g. 3/8 (K counts from 1, as Slurm's --array=1-N)";
        let (k, n) = spec.split_once('/').ok_or(usage)?;
        let num = |s: &str, what: &str| {
            s.trim()
                .parse::<u64>()
                .map_err(|e| format!("{what} {s:?} is not a whole number ({e}); {usage}"))
        };
        let (index, count) = (num(k, "K")?, num(n, "N")?);
        if count == 0 {
            return Err(format!("N must be at least 1; {usage}"));
        }
        if index == 0 || index > count {
            return Err(format!(
                "K must be between 1 and {count}, got {index}; {usage}"
            ));
        }
        Ok(Self { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The indices of this shard's runs among a study's `total`.
    pub fn runs(&self, total: u64) -> Vec<u64> {
        (self.index - 1..total)
            .step_by(self.count as usize)
            .collect()
    }
}

/// One run's results: seed `seed` of setting `setting`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResults {
    /// The run's index in the study.
    pub run: u64,
    /// Its setting (index into [`Study::settings`]).
    pub setting: usize,
    /// Its seed (0-based, as `seeded` takes it).
    pub seed: u64,
    /// The learned controller's result, then the baselines'.
    pub results: Vec<ExperimentResult>,
}

/// What `--shard K/N --out FILE` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// [`SHARD_FORMAT_VERSION`].
    pub format_version: u32,
    /// The whole study.
    pub study: Study,
    /// Which share of it.
    pub shard: Shard,
    /// Wall seconds the shard took.
    pub wall_seconds: f64,
    /// Its worker threads.
    pub jobs: usize,
    /// Its runs, in run order.
    pub runs: Vec<RunResults>,
}

impl ShardFile {
    /// Writes the file atomically (a temporary file renamed over `path`).
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        let mut bytes = serde_json::to_vec(self)?;
        bytes.push(b'\n');
        snn_nav_persist::write_atomic(path, &bytes)?;
        Ok(())
    }

    /// Reads a shard file, refusing another format or version.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let bytes = std::fs::read(path)
            .with_context(|| format!("reading shard file {}", path.display()))?;
        let v: serde_json::Value = serde_json::from_slice(&bytes)
            .with_context(|| format!("{}: not JSON (a torn or foreign file?)", path.display()))?;
        let format = v.get("format").and_then(|f| f.as_str());
        let version = v.get("format_version").and_then(serde_json::Value::as_u64);
        if format != Some(SHARD_FORMAT) || version != Some(u64::from(SHARD_FORMAT_VERSION)) {
            bail!(
                "{}: not a {SHARD_FORMAT:?} file of version {SHARD_FORMAT_VERSION} (format {}, version {})",
                path.display(),
                format.map_or("none".into(), |f| format!("{f:?}")),
                version.map_or("none".into(), |v| v.to_string())
            );
        }
        let file: Self = serde_json::from_value(v)
            .with_context(|| format!("{}: malformed shard file", path.display()))?;
        let Shard { index, count } = file.shard;
        if count == 0 || index == 0 || index > count {
            bail!("{}: bad shard {index}/{count}", path.display());
        }
        Ok(file)
    }
}

/// Shards merged: the study, every run's results in run order, and the
/// shards' wall seconds summed.
#[derive(Debug)]
pub struct Merged {
    /// The study they share.
    pub study: Study,
    /// Each run's results, run `i` at `i`.
    pub runs: Vec<Vec<ExperimentResult>>,
    /// The shards' wall seconds, summed.
    pub wall_seconds: f64,
}

/// Reads and merges shard files: all of one study made by this build, each
/// of the N shards exactly once, each holding exactly its runs. Any other
/// case is an error naming the file and what is wrong.
pub fn merge(paths: &[PathBuf]) -> anyhow::Result<Merged> {
    let shards = paths
        .iter()
        .map(|p| ShardFile::read(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (Some(first), Some(first_path)) = (shards.first(), paths.first()) else {
        bail!("--merge needs at least one shard file");
    };
    let name = |p: &PathBuf| p.display().to_string();
    let (this_program, this_shipped) = (program(), shipped_fingerprint());
    if first.study.program != this_program || first.study.shipped != this_shipped {
        bail!(
            "{}: made by {} with shipped parameters {}, but this is {this_program} with {this_shipped}; merge with the build that ran the shards",
            name(first_path),
            first.study.program,
            first.study.shipped
        );
    }
    let count = first.shard.count;
    let mut owner: Vec<Option<&PathBuf>> = vec![None; count as usize];
    let total = first.study.runs();
    for (s, p) in shards.iter().zip(paths) {
        let diff = first.study.differences(&s.study);
        if !diff.is_empty() {
            bail!(
                "{} is a shard of another study than {}: {}",
                name(p),
                name(first_path),
                diff.join("; ")
            );
        }
        if s.shard.count != count {
            bail!(
                "{} is shard {} but {} is shard {}: the shards of one study must split it alike",
                name(p),
                s.shard,
                name(first_path),
                first.shard
            );
        }
        let slot = &mut owner[(s.shard.index - 1) as usize];
        if let Some(other) = slot {
            bail!(
                "{} and {} are both shard {}: give each shard once",
                name(other),
                name(p),
                s.shard
            );
        }
        *slot = Some(p);
        let expected = s.shard.runs(total);
        let held: Vec<u64> = s.runs.iter().map(|r| r.run).collect();
        if held != expected {
            bail!(
                "{}: shard {} of a study of {total} runs should hold {} runs, it holds {} (runs {})",
                name(p),
                s.shard,
                expected.len(),
                held.len(),
                short(&serde_json::json!(held))
            );
        }
    }
    let missing: Vec<String> = owner
        .iter()
        .enumerate()
        .filter(|(_, o)| o.is_none())
        .map(|(i, _)| format!("{}/{count}", i + 1))
        .collect();
    if !missing.is_empty() {
        bail!(
            "missing shard{} {} of the study of {} (given {} of {count})",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            name(first_path),
            shards.len()
        );
    }
    let study = first.study.clone();
    let wall_seconds = shards.iter().map(|s| s.wall_seconds).sum();
    let mut runs: Vec<Option<Vec<ExperimentResult>>> = vec![None; total as usize];
    for s in shards {
        for r in s.runs {
            runs[r.run as usize] = Some(r.results);
        }
    }
    Ok(Merged {
        study,
        runs: runs
            .into_iter()
            .map(|r| r.expect("every run checked to be in its shard"))
            .collect(),
        wall_seconds,
    })
}
