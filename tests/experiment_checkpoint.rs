//! `snn-nav experiment` killed (SIGKILL) at a seeded pseudo-random moment
//! after its first training checkpoint, then `--resume`d, ends with exactly
//! the results of a run straight through; a torn newest checkpoint is
//! skipped (with a warning naming it) for the previous one; SIGTERM writes
//! a checkpoint and stops cleanly.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use snn_nav_testkit::{Running, run_ok};

const LIMIT: Duration = Duration::from_secs(300);

/// A short protocol: enough training for several episodes, two test ones.
const PARAMS: [&str; 3] = [
    "launcher:protocol.train.sim_seconds:=600.0",
    "launcher:protocol.test.episodes:=2",
    "launcher:checkpoint.keep:=4",
];

fn experiment(extra: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    cmd.arg("experiment");
    for p in PARAMS {
        cmd.args(["-p", p]);
    }
    cmd.args(extra)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

fn checkpoints(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == "ckpt"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn resume(dir: &Path) -> (String, String) {
    let d = dir.to_str().unwrap();
    let mut r = Running::spawn(
        "snn-nav experiment --resume",
        experiment(&["--json", "--checkpoint-dir", d, "--resume"]),
        LIMIT,
    );
    let out = r.stdout();
    let err = String::from_utf8_lossy(&r.output().unwrap().stderr).into_owned();
    (out, err)
}

#[test]
fn killed_and_resumed_equals_straight_through() {
    let straight = run_ok("snn-nav experiment", experiment(&["--json"]), LIMIT);
    assert!(straight.starts_with('{'), "{straight}");

    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ckpt");
    let d = dir.to_str().unwrap();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(20240611);
    let mut child = Running::spawn(
        "snn-nav experiment --checkpoint-dir",
        experiment(&["--checkpoint-dir", d, "--checkpoint-every-episodes", "1"]),
        LIMIT,
    );
    // Wait for a first checkpoint, then kill at a pseudo-random moment.
    let t0 = Instant::now();
    while checkpoints(&dir).is_empty() && !child.poll() {
        assert!(t0.elapsed() < LIMIT, "no checkpoint");
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(rng.random_range(0..400)));
    child.kill();
    let n = checkpoints(&dir).len();
    assert!(n >= 1);
    eprintln!("killed with {n} checkpoint(s) on disk");

    let (resumed, log) = resume(&dir);
    assert!(log.contains("resumed from checkpoint"), "{log}");
    assert!(
        resumed == straight,
        "resumed run differs from the straight one"
    );

    // Tear the newest checkpoint: resume warns, names it, and falls back
    // to the previous one, with the same results.
    let all = checkpoints(&dir);
    assert!(all.len() >= 2, "{all:?}");
    let newest = all.last().unwrap();
    let bytes = std::fs::read(newest).unwrap();
    std::fs::write(newest, &bytes[..bytes.len() / 2]).unwrap();
    let (again, log) = resume(&dir);
    let name = newest.file_name().unwrap().to_str().unwrap();
    assert!(
        log.contains("warning: skipped bad checkpoint") && log.contains(name),
        "{log}"
    );
    assert!(again == straight, "fallback resume differs");
}

#[test]
fn sigterm_writes_a_checkpoint_and_stops() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ckpt");
    let d = dir.to_str().unwrap();
    // Checkpoints only on request: every 10000 episodes.
    let mut child = Running::spawn(
        "snn-nav experiment (SIGTERM)",
        experiment(&[
            "--checkpoint-dir",
            d,
            "--checkpoint-every-episodes",
            "10000",
        ]),
        LIMIT,
    );
    // Give it time to install its handler (it loads configs first).
    std::thread::sleep(Duration::from_millis(300));
    let ok = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let out = child.wait();
    let log = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{}: {log}", out.status);
    if log.contains("stopped at training episode") {
        assert_eq!(checkpoints(&dir).len(), 1, "{log}");
        let (resumed, _) = resume(&dir);
        let straight = run_ok("snn-nav experiment", experiment(&["--json"]), LIMIT);
        assert!(resumed == straight);
    } else {
        // It finished training before the signal: nothing to resume.
        eprintln!("finished before SIGTERM:\n{log}");
    }
}
