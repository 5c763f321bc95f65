//! Grid and shard parsing; shards merged equal an unsharded run.

use std::path::{Path, PathBuf};

use super::grid::{self, GridAxis};
use super::study::{Shard, ShardFile, Study};
use super::{SweepArgs, run};

/// A protocol short enough for tests: 20 s of training, 2 testing
/// episodes of at most 25 s.
const TINY: [&str; 4] = [
    "launcher:protocol.train.sim_seconds:=20.0",
    "launcher:protocol.test.episodes:=2",
    "launcher:protocol.test.timeout:=25.0",
    "launcher:protocol.record.raster_seconds:=0.2",
];

fn args(seeds: u64, params: &[&str], grid: &[&str]) -> SweepArgs {
    SweepArgs {
        seeds,
        jobs: Some(2),
        params_files: Vec::new(),
        params: params.iter().map(|s| (*s).to_owned()).collect(),
        verbose: false,
        baselines: false,
        json: None,
        grid: grid.iter().map(|g| g.parse().unwrap()).collect(),
        shard: None,
        out: None,
        merge: Vec::new(),
    }
}

fn run_text(a: &SweepArgs) -> anyhow::Result<String> {
    let mut out = Vec::new();
    run(a, &mut out)?;
    Ok(String::from_utf8(out).unwrap())
}

/// The output without its last line (wall time, or the merge's note).
fn table(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[..lines.len() - 1].join("\n")
}

fn shard(a: &SweepArgs, spec: &str, path: &Path) {
    let mut a = a.clone_args();
    a.shard = Some(spec.parse().unwrap());
    a.out = Some(path.to_owned());
    let text = run_text(&a).unwrap();
    assert!(text.starts_with(&format!("shard {spec}: ")), "{text}");
}

fn merge(paths: &[PathBuf], json: Option<&Path>) -> anyhow::Result<String> {
    let mut a = args(10, &[], &[]);
    a.merge = paths.to_vec();
    a.json = json.map(Path::to_owned);
    run_text(&a)
}

impl SweepArgs {
    fn clone_args(&self) -> Self {
        Self {
            seeds: self.seeds,
            jobs: self.jobs,
            params_files: self.params_files.clone(),
            params: self.params.clone(),
            verbose: self.verbose,
            baselines: self.baselines,
            json: self.json.clone(),
            grid: self.grid.clone(),
            shard: self.shard,
            out: self.out.clone(),
            merge: self.merge.clone(),
        }
    }
}

#[test]
fn grid_axes_parse() {
    let a: GridAxis = "brain:decoding.turn_gain=10,20, 30".parse().unwrap();
    assert_eq!(a.node, "brain");
    assert_eq!(a.name, "decoding.turn_gain");
    assert_eq!(a.values, ["10", "20", "30"]);
    assert_eq!(a.override_for(2), "brain:decoding.turn_gain:=30");
    let b: GridAxis = "launcher:obstacles:=3".parse().unwrap();
    assert_eq!(
        (b.param().as_str(), &b.values[..]),
        ("launcher:obstacles", &["3".to_owned()][..])
    );
    let d: GridAxis = "brain:x=a:=b".parse().unwrap();
    assert_eq!(
        (d.name.as_str(), &d.values[..]),
        ("x", &["a:=b".to_owned()][..])
    );
    let c: GridAxis = "brain:x.y=[1, 2],[3, 4],'a,b'".parse().unwrap();
    assert_eq!(c.values, ["[1, 2]", "[3, 4]", "'a,b'"]);
    let s = grid::settings(&[a, b, c]);
    assert_eq!(s.len(), 9);
    assert_eq!(
        s[1],
        [
            "brain:decoding.turn_gain:=10",
            "launcher:obstacles:=3",
            "brain:x.y:=[3, 4]"
        ]
    );
    assert_eq!(
        grid::label(&s[8]),
        "brain:decoding.turn_gain=30, launcher:obstacles=3, brain:x.y='a,b'"
    );
    assert_eq!(grid::settings(&[]), vec![Vec::<String>::new()]);
}

#[test]
fn bad_grid_axes_say_why() {
    let err = |spec: &str| spec.parse::<GridAxis>().unwrap_err();
    assert!(err("decoding.turn_gain=1,2").contains("expected NODE:NAME=V1,V2"));
    assert!(err("robot:turn_gain=1").contains("unknown node \"robot\""));
    assert!(err("brain:decoding.turn_gain").contains("expected NODE:NAME=V1,V2"));
    assert!(err("brain:=1").contains("bad parameter name"));
    assert!(err("brain:decoding..turn_gain=1").contains("bad parameter name"));
    assert!(err("brain:decoding.turn_gain=").contains("no values for brain:decoding.turn_gain"));
    assert!(
        err("brain:decoding.turn_gain=1,,2")
            .contains("value 2 of brain:decoding.turn_gain is empty")
    );
    assert!(
        err("brain:decoding.turn_gain=1,2,1")
            .contains("\"1\" of brain:decoding.turn_gain is given twice")
    );
    assert!(err("brain:x=[1,2").contains("unclosed"));
    assert!(err("brain:x=1]").contains("unbalanced"));
}

#[test]
fn grid_values_are_typed_before_anything_runs() {
    let study = |grid: &[&str], params: &[&str]| {
        let a = args(1, params, grid);
        Study::new(&[], &a.params, &a.grid, 1, false).map(|_| ())
    };
    study(&["brain:decoding.turn_gain=10,20.5"], &[]).unwrap();
    let e = format!(
        "{:#}",
        study(&["brain:decoding.turn_gian=10"], &[]).unwrap_err()
    );
    assert!(
        e.contains("--grid brain:decoding.turn_gian: value \"10\""),
        "{e}"
    );
    assert!(e.contains("unknown parameter `decoding.turn_gian`"), "{e}");
    let e = format!(
        "{:#}",
        study(&["brain:decoding.turn_gain=10,fast"], &[]).unwrap_err()
    );
    assert!(
        e.contains("--grid brain:decoding.turn_gain: value \"fast\""),
        "{e}"
    );
    assert!(e.contains("decoding.turn_gain"), "{e}");
    let e = format!(
        "{:#}",
        study(&["launcher:obstacles=3,-1"], &[]).unwrap_err()
    );
    assert!(e.contains("value \"-1\""), "{e}");
    let e = format!(
        "{:#}",
        study(&["launcher:obstacles=3"], &["launcher:obstacles:=5"]).unwrap_err()
    );
    assert!(e.contains("also set by -p launcher:obstacles:=5"), "{e}");
    let e = format!(
        "{:#}",
        study(&["launcher:obstacles=3", "launcher:obstacles=4"], &[]).unwrap_err()
    );
    assert!(e.contains("two grid axes"), "{e}");
    // A study never runs when a value is bad: this would take minutes.
    let mut a = args(10, &[], &["brain:decoding.turn_gain=1,x"]);
    a.baselines = true;
    assert!(run_text(&a).is_err());
}

#[test]
fn shards_parse_and_partition_the_runs() {
    assert_eq!(
        "3/8".parse::<Shard>().unwrap(),
        Shard { index: 3, count: 8 }
    );
    assert_eq!("1/1".parse::<Shard>().unwrap().to_string(), "1/1");
    for (bad, why) in [
        ("0/4", "K must be between 1 and 4, got 0"),
        ("5/4", "K must be between 1 and 4, got 5"),
        ("1/0", "N must be at least 1"),
        ("2", "expected K/N"),
        ("a/4", "K \"a\" is not a whole number"),
        ("1/-4", "N \"-4\" is not a whole number"),
    ] {
        let e = bad.parse::<Shard>().unwrap_err();
        assert!(e.contains(why), "{bad}: {e}");
    }
    for count in 1..=5 {
        let mut all: Vec<u64> = (1..=count)
            .flat_map(|index| Shard { index, count }.runs(7))
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..7).collect::<Vec<_>>(), "N = {count}");
    }
    assert_eq!(Shard { index: 2, count: 3 }.runs(7), [1, 4]);
}

/// The whole point: shards run apart and merged give the unsharded run's
/// table and JSON, byte for byte (2 settings × 2 seeds, baselines on, 3
/// shards of 2, 1 and 1 runs, merged out of order).
#[test]
fn merged_shards_equal_the_unsharded_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = args(2, &TINY, &["launcher:obstacles=2,4"]);
    a.baselines = true;
    let whole_json = dir.path().join("whole.json");
    a.json = Some(whole_json.clone());
    let whole = run_text(&a).unwrap();
    assert!(
        whole.starts_with(
            "setting 1/2: launcher:obstacles=2\nmean ± 95 % CI over 2 training seeds, 2 obstacles"
        ),
        "{whole}"
    );
    assert!(
        whole.contains(
            "setting 2/2: launcher:obstacles=4\nmean ± 95 % CI over 2 training seeds, 4 obstacles"
        ),
        "{whole}"
    );
    assert!(whole.contains("  q-learning"), "{whole}");
    let mut a = a.clone_args();
    a.json = None;
    let paths: Vec<PathBuf> = (1..=3)
        .map(|k| dir.path().join(format!("s{k}.json")))
        .collect();
    for (k, p) in paths.iter().enumerate() {
        shard(&a, &format!("{}/3", k + 1), p);
    }
    let merged_json = dir.path().join("merged.json");
    let order = [paths[2].clone(), paths[0].clone(), paths[1].clone()];
    let merged = merge(&order, Some(&merged_json)).unwrap();
    assert_eq!(table(&merged), table(&whole));
    assert!(
        merged
            .lines()
            .last()
            .unwrap()
            .starts_with("(merged 3 shards"),
        "{merged}"
    );
    let (w, m) = (
        std::fs::read(&whole_json).unwrap(),
        std::fs::read(&merged_json).unwrap(),
    );
    assert!(w == m, "merged JSON differs from the unsharded run's");
    let v: serde_json::Value = serde_json::from_slice(&w).unwrap();
    assert_eq!(v[1]["setting"][0], "launcher:obstacles:=4");
    assert_eq!(v[1]["results"].as_array().unwrap().len(), 2);
    assert_eq!(v[1]["results"][0].as_array().unwrap().len(), 4);
}

/// Without --grid the JSON is what it always was: per seed, its results.
#[test]
fn one_setting_merges_to_the_plain_json() {
    let dir = tempfile::tempdir().unwrap();
    let a = args(2, &TINY, &[]);
    let mut w = a.clone_args();
    w.json = Some(dir.path().join("whole.json"));
    let whole = run_text(&w).unwrap();
    assert!(
        whole.starts_with("mean ± 95 % CI over 2 training seeds, 3 obstacles"),
        "{whole}"
    );
    let p = dir.path().join("only.json");
    shard(&a, "1/1", &p);
    let merged = merge(&[p], Some(&dir.path().join("merged.json"))).unwrap();
    assert_eq!(table(&merged), table(&whole));
    let w = std::fs::read(dir.path().join("whole.json")).unwrap();
    assert_eq!(w, std::fs::read(dir.path().join("merged.json")).unwrap());
    let v: serde_json::Value = serde_json::from_slice(&w).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 2);
    assert_eq!(v[0][0]["controller"], "snn");
}

/// Shards of no seeds run nothing: quick files to refuse merges with.
#[test]
fn bad_merges_name_the_file_and_what_differs() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let study = args(0, &TINY, &["brain:decoding.turn_gain=10,20"]);
    for k in 1..=3 {
        shard(&study, &format!("{k}/3"), &p(&format!("s{k}.json")));
    }
    let other = args(
        0,
        &["launcher:obstacles:=5"],
        &["brain:decoding.turn_gain=10,20"],
    );
    shard(&other, "3/3", &p("other3.json"));
    shard(&study, "1/4", &p("four1.json"));
    let err = |files: &[&str]| {
        let paths: Vec<PathBuf> = files.iter().map(|f| p(f)).collect();
        format!("{:#}", merge(&paths, None).unwrap_err())
    };
    merge(&[p("s2.json"), p("s1.json"), p("s3.json")], None).unwrap();
    let e = err(&["s1.json", "s2.json"]);
    assert!(e.contains("missing shard 3/3"), "{e}");
    let e = err(&["s1.json", "s2.json", "s2.json", "s3.json"]);
    assert!(
        e.contains("s2.json and") && e.contains("are both shard 2/3"),
        "{e}"
    );
    let e = err(&["s1.json", "s2.json", "other3.json"]);
    assert!(
        e.contains("other3.json is a shard of another study than"),
        "{e}"
    );
    assert!(e.contains("`params`"), "{e}");
    let e = err(&["s1.json", "four1.json"]);
    assert!(e.contains("four1.json is shard 1/4 but"), "{e}");
    std::fs::write(p("torn.json"), b"{\"format\": \"snn-nav sw").unwrap();
    let e = err(&["s1.json", "torn.json"]);
    assert!(e.contains("torn.json: not JSON"), "{e}");
    std::fs::write(p("foreign.json"), b"[[]]").unwrap();
    let e = err(&["foreign.json"]);
    assert!(
        e.contains("foreign.json: not a \"snn-nav sweep shard\" file"),
        "{e}"
    );
    let mut f = ShardFile::read(&p("s1.json")).unwrap();
    f.study.seeds = 1;
    f.write(&p("lying.json")).unwrap();
    let e = err(&["lying.json", "s2.json"]);
    assert!(
        e.contains("lying.json: shard 1/3 of a study of 2 runs should hold 1 runs, it holds 0"),
        "{e}"
    );
    let mut f = ShardFile::read(&p("s1.json")).unwrap();
    f.study.program = "snn-nav 0.0.1".into();
    f.write(&p("old.json")).unwrap();
    let e = err(&["old.json"]);
    assert!(e.contains("made by snn-nav 0.0.1"), "{e}");
    assert!(err(&["nonexistent.json"]).contains("nonexistent.json"));
}
