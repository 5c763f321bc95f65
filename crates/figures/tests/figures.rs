//! The figures from a small synthetic experiment: every file written and
//! readable, missing data skipped, errors naming the path.

use std::path::Path;

use snn_nav_config::{ParamFile, shipped};
use snn_nav_experiment::{
    Block, EpisodeRecord, ExperimentResult, PhaseResult, RasterRecord, WeightChange, WeightMatrix,
    WeightSample,
};
use snn_nav_figures::{FIGURES, FigureError, FigureOutcome, write_figures, written_paths};
use snn_nav_world::{Outcome, Scenario, WorldConfig};

/// The shipped world with the launcher's obstacle count.
fn world() -> WorldConfig {
    let mut w: WorldConfig = ParamFile::parse(shipped::SIMULATOR, "simulator.yaml")
        .unwrap()
        .node_params("/", "simulator")
        .unwrap()
        .deserialize_at(&["world"])
        .unwrap();
    w.obstacles.count = ParamFile::parse(shipped::EXPERIMENT, "experiment.yaml")
        .unwrap()
        .node_params("/", "launcher")
        .unwrap()
        .deserialize_at(&["obstacles"])
        .unwrap();
    w
}

/// An episode on scenario `seed`: a straight path from its start towards
/// its target, `frac` of the way.
fn episode(world: &WorldConfig, i: u32, seed: u64, outcome: Option<Outcome>) -> EpisodeRecord {
    let s = Scenario::generate(world, seed).unwrap();
    let (x0, y0) = (s.start.x, s.start.y);
    let (x1, y1) = (s.target.position[0], s.target.position[1]);
    let frac = if outcome == Some(Outcome::Reached) {
        0.97
    } else {
        0.5
    };
    let n = 40;
    let trajectory = (0..=n)
        .map(|k| {
            let f = frac * f64::from(k) / f64::from(n);
            let wobble = 0.1 * (f * 12.0).sin();
            [
                (x0 + f * (x1 - x0) + wobble) as f32,
                (y0 + f * (y1 - y0)) as f32,
                s.start.theta as f32,
            ]
        })
        .collect();
    EpisodeRecord {
        episode: i,
        scenario_seed: Some(seed),
        outcome,
        duration: 4.0 + f64::from(i),
        path_length: 2.0,
        straight_line_distance: 1.5,
        trajectory,
    }
}

const PRE: [&str; 4] = ["tarL", "tarR", "obsL", "obsR"];
const POST: [&str; 2] = ["ML", "MR"];

fn matrix(f: impl Fn(u32, u32) -> f64) -> WeightMatrix {
    let (pre, post) = (8u32, 6u32);
    WeightMatrix {
        pre,
        post,
        w: (0..pre)
            .flat_map(|i| (0..post).map(move |j| (i, j)))
            .map(|(i, j)| f(i, j))
            .collect(),
        pre_groups: PRE
            .iter()
            .enumerate()
            .map(|(k, n)| Block {
                name: (*n).into(),
                start: 2 * k as u32,
                len: 2,
            })
            .collect(),
        post_groups: POST
            .iter()
            .enumerate()
            .map(|(k, n)| Block {
                name: (*n).into(),
                start: 3 * k as u32,
                len: 3,
            })
            .collect(),
    }
}

fn raster(seed: u32) -> RasterRecord {
    // Network order, as the brain records it: motor first.
    let groups: Vec<Block> = [("ML", 0, 4), ("MR", 4, 4), ("tarL", 8, 2), ("tarR", 10, 2)]
        .into_iter()
        .chain([("obsL", 12, 2), ("obsR", 14, 2)])
        .map(|(n, s, l)| Block {
            name: n.into(),
            start: s,
            len: l,
        })
        .collect();
    RasterRecord {
        t0: 0.0,
        duration: 1.0,
        spikes: (0..200u32)
            .map(|k| (((k * 37 + seed) % 1000) as f32, (k * 7 + seed) % 16))
            .collect(),
        groups,
        dropped: 0,
    }
}

fn synthetic() -> ExperimentResult {
    let w = world();
    let outcomes = [
        Some(Outcome::Collided),
        Some(Outcome::TimedOut),
        Some(Outcome::Reached),
        Some(Outcome::Reached),
        None,
    ];
    let train_eps = outcomes
        .iter()
        .enumerate()
        .map(|(i, &o)| episode(&w, i as u32, 100 + i as u64, o))
        .collect();
    let test_eps = [Outcome::Reached, Outcome::TimedOut, Outcome::Collided]
        .iter()
        .enumerate()
        .map(|(i, &o)| episode(&w, i as u32, 900 + i as u64, Some(o)))
        .collect();
    let weights = (0..6)
        .map(|k| WeightSample {
            t: f64::from(k) * 4.0,
            groups: PRE
                .iter()
                .flat_map(|p| POST.iter().map(move |q| (p, q)))
                .enumerate()
                .map(|(g, (p, q))| {
                    (
                        (*p).to_string(),
                        (*q).to_string(),
                        1.0 + 0.1 * f64::from(k) * (g as f64 - 3.5),
                    )
                })
                .collect(),
        })
        .collect();
    let before = matrix(|_, _| 1.0);
    let after = matrix(|i, j| 1.0 + 0.05 * (f64::from(i) - f64::from(j)));
    ExperimentResult {
        controller: "snn".into(),
        train: PhaseResult {
            episodes: train_eps,
            sim_seconds: 20.0,
            weights,
            raster: Some(raster(1)),
            first_reward: Some(WeightChange {
                t: 9.5,
                window: 1.0,
                before,
                after,
            }),
            ..PhaseResult::default()
        },
        test: PhaseResult {
            episodes: test_eps,
            sim_seconds: 15.0,
            weights: Vec::new(),
            raster: Some(raster(2)),
            first_reward: None,
            ..PhaseResult::default()
        },
    }
}

/// Width and height of a PNG, after checking its signature and decoding
/// it whole.
fn png_size(path: &Path) -> (u32, u32, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}: not a PNG",
        path.display()
    );
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The SVG's text, after checking it is a whole SVG document with balanced
/// text elements.
fn svg_text(path: &Path) -> String {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(s.starts_with("<svg "), "{}", path.display());
    assert!(s.trim_end().ends_with("</svg>"), "{}", path.display());
    assert_eq!(
        s.matches("<text").count(),
        s.matches("</text>").count(),
        "{}",
        path.display()
    );
    assert_eq!(s.matches("<svg").count(), 1);
    s
}

#[test]
fn every_figure_is_written_as_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    // SNN_NAV_FIGURES_TEST_OUT=DIR keeps the figures there, to look at.
    let out = std::env::var_os("SNN_NAV_FIGURES_TEST_OUT")
        .map_or_else(|| dir.path().join("figs/nested"), Into::into);
    let outcomes = write_figures(&synthetic(), &world(), &out).unwrap();
    assert_eq!(
        outcomes.iter().map(|o| o.name()).collect::<Vec<_>>(),
        FIGURES.to_vec()
    );
    // Trajectories: 4 completed training episodes (2 x 3 grid, one row
    // partly empty), 3 testing (one row).
    let sizes = [
        (1260, 980),
        (1260, 540),
        (1200, 700),
        (1200, 760),
        (1200, 760),
        (1400, 680),
        (1200, 640),
    ];
    let labels: [&[&str]; 7] = [
        &[
            "Training trajectories",
            "reached",
            "collided",
            "timed out",
            "x (m)",
            "obstacle",
        ],
        &["Testing trajectories", "reached", "collided", "timed out"],
        &[
            "tarL-&gt;MR",
            "obsR-&gt;ML",
            "training time (s)",
            "mean synaptic weight",
            "first reward",
        ],
        &["tarL", "obsR", "ML", "MR", "sensory", "motor", "time (s)"],
        &["testing", "tarR", "MR"],
        &["\u{394}w", "t = 9.5 s", "tarR-&gt;MR", "obsL"],
        &["training: reached", "testing: collided", "training episode"],
    ];
    for ((o, size), want) in outcomes.iter().zip(sizes).zip(labels) {
        let FigureOutcome::Written { name, png, svg } = o else {
            panic!("{} skipped: {o:?}", o.name());
        };
        assert_eq!(png, &out.join(format!("{name}.png")));
        assert_eq!(svg, &out.join(format!("{name}.svg")));
        let (w, h, pixels) = png_size(png);
        assert_eq!((w, h), size, "{name}");
        // Drawn, not blank: dark pixels (text, axes) and colour.
        let dark = pixels
            .chunks(3)
            .filter(|p| p.iter().all(|&c| c < 60))
            .count();
        let coloured = pixels
            .chunks(3)
            .filter(|p| p.iter().max().unwrap() - p.iter().min().unwrap() > 80)
            .count();
        assert!(dark > 500, "{name}: {dark} dark pixels");
        assert!(coloured > 100, "{name}: {coloured} coloured pixels");
        // The title row holds text.
        let title_dark = pixels[..(w * 40 * 3) as usize]
            .chunks(3)
            .filter(|p| p[0] < 100)
            .count();
        assert!(title_dark > 200, "{name}: no title text ({title_dark})");
        let text = svg_text(svg);
        for label in want {
            assert!(text.contains(label), "{name}.svg lacks {label:?}");
        }
    }
    assert_eq!(written_paths(&outcomes).len(), 2 * FIGURES.len());
}

#[test]
fn figures_are_deterministic() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let r = synthetic();
    let pa = written_paths(&write_figures(&r, &world(), a.path()).unwrap());
    let pb = written_paths(&write_figures(&r, &world(), b.path()).unwrap());
    for (x, y) in pa.iter().zip(&pb) {
        assert_eq!(
            std::fs::read(x).unwrap(),
            std::fs::read(y).unwrap(),
            "{}",
            x.display()
        );
    }
}

#[test]
fn missing_data_skips_figures_without_error() {
    let dir = tempfile::tempdir().unwrap();
    // An untrained baseline: no training phase, no raster, no weights.
    let mut r = synthetic();
    r.controller = "braitenberg".into();
    r.train = PhaseResult::default();
    r.test.raster = None;
    let outcomes = write_figures(&r, &world(), dir.path()).unwrap();
    let written: Vec<&str> = outcomes
        .iter()
        .filter(|o| matches!(o, FigureOutcome::Written { .. }))
        .map(|o| o.name())
        .collect();
    assert_eq!(written, ["trajectories_test"]);
    for o in &outcomes {
        if let FigureOutcome::Skipped { name, reason } = o {
            assert!(!reason.is_empty());
            assert!(!dir.path().join(format!("{name}.png")).exists());
            assert!(!dir.path().join(format!("{name}.svg")).exists());
        }
    }
    let reason = |n: &str| match outcomes.iter().find(|o| o.name() == n).unwrap() {
        FigureOutcome::Skipped { reason, .. } => reason.clone(),
        o => panic!("{o:?}"),
    };
    assert!(
        reason("raster_test").contains("raster"),
        "{}",
        reason("raster_test")
    );
    assert!(
        reason("weights").contains("training"),
        "{}",
        reason("weights")
    );

    // Nothing at all.
    let empty = ExperimentResult {
        controller: "none".into(),
        train: PhaseResult::default(),
        test: PhaseResult::default(),
    };
    let outcomes = write_figures(&empty, &world(), dir.path()).unwrap();
    assert!(
        outcomes
            .iter()
            .all(|o| matches!(o, FigureOutcome::Skipped { .. }))
    );

    // Episodes without trajectories, a training phase with no target
    // reached (no first reward), a weight change of inconsistent shape.
    let mut r = synthetic();
    for e in &mut r.test.episodes {
        e.trajectory.clear();
    }
    r.train.first_reward.as_mut().unwrap().after.w.pop();
    let outcomes = write_figures(&r, &world(), dir.path()).unwrap();
    let skipped: Vec<&str> = outcomes
        .iter()
        .filter(|o| matches!(o, FigureOutcome::Skipped { .. }))
        .map(|o| o.name())
        .collect();
    assert_eq!(skipped, ["trajectories_test", "weight_change_first_reward"]);
}

#[test]
fn a_world_that_does_not_match_is_said_not_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let mut w = world();
    w.obstacles.count = 5;
    let outcomes = write_figures(&synthetic(), &w, dir.path()).unwrap();
    let FigureOutcome::Written { svg, .. } = &outcomes[0] else {
        panic!("{:?}", outcomes[0]);
    };
    assert!(svg_text(svg).contains("does not match the world config"));
}

#[test]
fn odd_values_do_not_panic() {
    let dir = tempfile::tempdir().unwrap();
    let mut r = synthetic();
    r.train.sim_seconds = f64::NAN;
    r.train.weights[2].groups[0].2 = f64::INFINITY;
    r.train.episodes[0].trajectory[3] = [f32::NAN, f32::INFINITY, 0.0];
    r.train.episodes[1].scenario_seed = None;
    let raster = r.train.raster.as_mut().unwrap();
    raster.duration = f64::INFINITY;
    raster.dropped = 12;
    raster.spikes.push((5.0, 999));
    let change = r.train.first_reward.as_mut().unwrap();
    change.after.w[0] = f64::NAN;
    change.before.pre_groups[0].start = u32::MAX;
    r.test.raster.as_mut().unwrap().groups[0].start = u32::MAX;
    let outcomes = write_figures(&r, &world(), dir.path()).unwrap();
    let skipped: Vec<&str> = outcomes
        .iter()
        .filter(|o| matches!(o, FigureOutcome::Skipped { .. }))
        .map(|o| o.name())
        .collect();
    assert_eq!(skipped, ["raster_test"]);
    let FigureOutcome::Written { svg, .. } = &outcomes[0] else {
        panic!()
    };
    assert!(svg_text(svg).contains("no scenario seed"));
}

#[test]
fn an_unwritable_output_dir_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("not-a-dir");
    std::fs::write(&file, b"x").unwrap();
    let out = file.join("figs");
    let err = write_figures(&synthetic(), &world(), &out).unwrap_err();
    assert!(matches!(err, FigureError::CreateDir { .. }), "{err:?}");
    assert!(
        err.to_string().contains(&out.display().to_string()),
        "{err}"
    );
}

#[test]
fn an_unwritable_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    // A directory where the PNG should go.
    let blocker = dir.path().join("weights.png");
    std::fs::create_dir(&blocker).unwrap();
    let err = write_figures(&synthetic(), &world(), dir.path()).unwrap_err();
    assert!(matches!(err, FigureError::Write { .. }), "{err:?}");
    assert!(
        err.to_string().contains(&blocker.display().to_string()),
        "{err}"
    );
}
