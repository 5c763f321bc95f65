//! Trajectory panels (paper Figures 6A, 7A): each chosen episode's arena,
//! obstacles, target, start pose and path, its outcome in the title.
//!
//! Moving obstacles are drawn at their start pose faded, their centre's
//! path as a line and at their end pose solid. Their motion does not depend
//! on the robot (it only ends with the episode), so it is replayed from the
//! regenerated scenario for the episode's duration
//! ([`ObstacleMotion`]) rather than recorded.

use std::f64::consts::TAU;

use plotters::coord::Shift;
use plotters::prelude::*;
use snn_nav_experiment::{EpisodeRecord, PhaseResult};
use snn_nav_world::{ObstacleMotion, Outcome, Pose2, Scenario, WorldConfig};

use crate::render::{DrawResult, Plot};
use crate::style::{LegendItem, Swatch, font, legend_row, num, rgba, title};

/// Which phase the panels show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Phase {
    Train,
    Test,
}

/// Most panels per figure (2 rows of 3).
const PANELS: usize = 6;
const COLS: usize = 3;
/// A regenerated start farther than this from the first recorded pose (m)
/// means the world config is not the experiment's (the first pose is taken
/// within `record.trajectory_every` periods of the start).
const START_TOLERANCE: f64 = 0.15;

const PATH: RGBColor = RGBColor(0x20, 0x20, 0x20);
const START: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);
const END: RGBColor = RGBColor(0xff, 0x7f, 0x0e);

/// Simulated seconds between the points of a replayed obstacle path.
const OBSTACLE_PATH_PERIOD: f64 = 0.05;

struct Panel<'a> {
    ep: &'a EpisodeRecord,
    /// The regenerated scenario, or why there is none.
    scenario: Result<Scenario, &'static str>,
    /// Each obstacle's poses over the episode (empty when none moves).
    obstacle_paths: Vec<Vec<Pose2>>,
}

pub(crate) struct Trajectories<'a> {
    heading: String,
    panels: Vec<Panel<'a>>,
    world: &'a WorldConfig,
}

/// The outcome as the titles say it.
pub(crate) fn outcome_text(o: Option<Outcome>) -> &'static str {
    match o {
        Some(Outcome::Reached) => "reached",
        Some(Outcome::Collided) => "collided",
        Some(Outcome::TimedOut) => "timed out",
        None => "cut by the budget",
    }
}

/// `k` indices spread evenly over `0..n` (first and last included).
fn spread(n: usize, k: usize) -> Vec<usize> {
    if n <= k {
        return (0..n).collect();
    }
    let mut v: Vec<usize> = (0..k)
        .map(|i| ((i as f64) * (n - 1) as f64 / (k - 1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

/// The panels' episodes (indices into `eps`): evenly spread, then for
/// testing every outcome that occurred is shown at least once, replacing
/// a panel of the most represented outcome.
fn choose(eps: &[&EpisodeRecord], phase: Phase) -> Vec<usize> {
    let mut picks = spread(eps.len(), PANELS);
    if phase == Phase::Test {
        let kinds = [Outcome::Reached, Outcome::Collided, Outcome::TimedOut];
        for kind in kinds {
            let shown = picks.iter().any(|&i| eps[i].outcome == Some(kind));
            let Some(first) = eps.iter().position(|e| e.outcome == Some(kind)) else {
                continue;
            };
            if shown {
                continue;
            }
            // Replace the last pick of the most frequent outcome among the
            // picks (never the only one of its kind).
            let count = |o| picks.iter().filter(|&&i| eps[i].outcome == o).count();
            let victim = picks
                .iter()
                .enumerate()
                .filter(|&(_, &i)| count(eps[i].outcome) > 1)
                .max_by_key(|&(_, &i)| (count(eps[i].outcome), i))
                .map(|(slot, _)| slot);
            match victim {
                Some(slot) => picks[slot] = first,
                None if picks.len() < PANELS => picks.push(first),
                None => {}
            }
            picks.sort_unstable();
            picks.dedup();
        }
    }
    picks
}

pub(crate) fn build<'a>(
    phase_result: &'a PhaseResult,
    world: &'a WorldConfig,
    controller: &str,
    phase: Phase,
) -> Result<Trajectories<'a>, String> {
    let word = match phase {
        Phase::Train => "training",
        Phase::Test => "testing",
    };
    let with_path: Vec<&EpisodeRecord> = phase_result
        .episodes
        .iter()
        .filter(|e| !e.trajectory.is_empty())
        .collect();
    if with_path.is_empty() {
        return Err(if phase_result.episodes.is_empty() {
            format!("no {word} episodes")
        } else {
            format!("no {word} trajectories recorded (record.trajectory_every = 0)")
        });
    }
    // Completed episodes; a phase with none shows what it has.
    let completed: Vec<&EpisodeRecord> = with_path
        .iter()
        .copied()
        .filter(|e| e.outcome.is_some())
        .collect();
    let pool = if completed.is_empty() {
        with_path
    } else {
        completed
    };
    let picks = choose(&pool, phase);
    let panels = picks
        .iter()
        .copied()
        .map(|i| {
            let ep = pool[i];
            let scenario = regenerate(ep, world);
            let obstacle_paths = match &scenario {
                Ok(s) if s.has_moving_obstacles() => replay(world, s, ep.duration),
                _ => Vec::new(),
            };
            Panel {
                ep,
                scenario,
                obstacle_paths,
            }
        })
        .collect();
    let heading = format!(
        "{} trajectories, {controller}: {} of {} {}episodes",
        match phase {
            Phase::Train => "Training",
            Phase::Test => "Testing",
        },
        picks.len(),
        pool.len(),
        if pool.iter().all(|e| e.outcome.is_some()) {
            "completed "
        } else {
            ""
        }
    );
    Ok(Trajectories {
        heading,
        panels,
        world,
    })
}

fn regenerate(ep: &EpisodeRecord, world: &WorldConfig) -> Result<Scenario, &'static str> {
    let seed = ep.scenario_seed.ok_or("no scenario seed")?;
    let s = Scenario::generate(world, seed).map_err(|_| "scenario not reproducible")?;
    let [x, y, _] = ep.trajectory[0];
    let d = (f64::from(x) - s.start.x).hypot(f64::from(y) - s.start.y);
    if d > START_TOLERANCE {
        return Err("scenario does not match the world config");
    }
    Ok(s)
}

/// Each obstacle's poses from the start for `duration` s of simulated time,
/// every [`OBSTACLE_PATH_PERIOD`] and at the end (empty if it cannot be
/// replayed).
fn replay(world: &WorldConfig, s: &Scenario, duration: f64) -> Vec<Vec<Pose2>> {
    let Ok(mut m) = ObstacleMotion::new(world, s) else {
        return Vec::new();
    };
    let dt = world.physics.dt;
    let steps = (duration / dt).round().max(0.0) as u64;
    let every = ((OBSTACLE_PATH_PERIOD / dt).round() as u64).max(1);
    let mut paths: Vec<Vec<Pose2>> = m.poses().map(|p| vec![p]).collect();
    for i in 1..=steps {
        m.step();
        if i % every == 0 || i == steps {
            for (path, p) in paths.iter_mut().zip(m.poses()) {
                path.push(p);
            }
        }
    }
    paths
}

/// The corners of a rectangle of half extents `[ex, ey]` at `pose`.
fn rectangle(pose: &Pose2, [ex, ey]: [f64; 2]) -> Vec<(f64, f64)> {
    let (sn, c) = pose.theta.sin_cos();
    [(-ex, -ey), (ex, -ey), (ex, ey), (-ex, ey)]
        .iter()
        .map(|&(a, b)| (pose.x + c * a - sn * b, pose.y + sn * a + c * b))
        .collect()
}

/// A circle of radius `r` around `(x, y)` as a polygon in world units.
fn circle(x: f64, y: f64, r: f64) -> Vec<(f64, f64)> {
    (0..48)
        .map(|k| {
            let a = TAU * k as f64 / 48.0;
            (x + r * a.cos(), y + r * a.sin())
        })
        .collect()
}

fn closed(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if let Some(&p) = v.first() {
        v.push(p);
    }
    v
}

impl Plot for Trajectories<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(COLS).max(1) as u32;
        let cols = self.panels.len().clamp(1, COLS) as u32;
        (cols * 420, 60 + rows * 440 + 40)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = title(root, &self.heading, 30.0)?;
        let (w, h) = body.dim_in_pixel();
        let (grid, foot) = body.split_vertically(h.saturating_sub(40));
        let rows = self.panels.len().div_ceil(COLS).max(1);
        let cols = self.panels.len().clamp(1, COLS);
        let cells = grid.split_evenly((rows, cols));
        for (panel, cell) in self.panels.iter().zip(&cells) {
            self.panel(cell, panel)?;
        }
        let _ = w;
        let obstacle = rgba(&self.world.obstacles.colour);
        let target = rgba(&self.world.target.colour);
        let mut items = vec![
            LegendItem::new("obstacle", obstacle, Swatch::Square),
            LegendItem::new("target", target, Swatch::Disc),
            LegendItem::new("start pose", START, Swatch::Pose),
            LegendItem::new("path", PATH, Swatch::Line),
            LegendItem::new("final pose", END, Swatch::Pose),
        ];
        if self.panels.iter().any(|p| !p.obstacle_paths.is_empty()) {
            items.insert(
                1,
                LegendItem::new("obstacle start", obstacle.mix(0.25), Swatch::Square),
            );
            items.insert(2, LegendItem::new("obstacle path", obstacle, Swatch::Line));
        }
        legend_row(&foot, &items)
    }
}

impl Trajectories<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        p: &Panel<'_>,
    ) -> DrawResult<DB> {
        let ep = p.ep;
        let mut caption = format!(
            "episode {}: {}, {} s",
            ep.episode,
            outcome_text(ep.outcome),
            num(ep.duration)
        );
        if let Err(why) = &p.scenario {
            caption = format!("{caption} ({why})");
        }
        let hx = 0.5 * self.world.arena.size_x;
        let hy = 0.5 * self.world.arena.size_y;
        let pad = 0.05 * hx.max(hy);
        // Equal aspect: shrink the cell so that the plot area has the
        // arena's proportions.
        let (cw, ch) = cell.dim_in_pixel();
        let (label_x, label_y, cap, m) = (40u32, 52u32, 34u32, 8u32);
        let avail_w = f64::from(cw.saturating_sub(label_y + 2 * m));
        let avail_h = f64::from(ch.saturating_sub(label_x + cap + 2 * m));
        let aspect = (hx + pad) / (hy + pad);
        let (pw, ph) = if avail_w / avail_h > aspect {
            (avail_h * aspect, avail_h)
        } else {
            (avail_w, avail_w / aspect)
        };
        let extra_w = ((avail_w - pw) / 2.0).max(0.0) as u32;
        let extra_h = ((avail_h - ph) / 2.0).max(0.0) as u32;
        let area = cell.margin(extra_h, extra_h, extra_w, extra_w);
        let mut chart = ChartBuilder::on(&area)
            .caption(caption, font(20.0))
            .margin(m)
            .x_label_area_size(label_x)
            .y_label_area_size(label_y)
            .build_cartesian_2d(-hx - pad..hx + pad, -hy - pad..hy + pad)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .x_labels(5)
            .y_labels(5)
            .label_style(font(14.0))
            .x_desc("x (m)")
            .y_desc("y (m)")
            .axis_desc_style(font(15.0))
            .draw()?;
        let walls = closed(vec![(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]);
        chart.draw_series(std::iter::once(PathElement::new(
            walls,
            BLACK.stroke_width(3),
        )))?;
        let r = self.world.robot.footprint_radius;
        if let Ok(s) = &p.scenario {
            for (i, o) in s.obstacles.iter().enumerate() {
                let start = Pose2::new(o.center[0], o.center[1], o.yaw);
                let path = p.obstacle_paths.get(i).filter(|_| o.is_moving());
                let at = match path {
                    // Moving: the start faded, the centre's path, the end solid.
                    Some(path) => {
                        chart.draw_series(std::iter::once(Polygon::new(
                            rectangle(&start, o.half_extents),
                            rgba(&o.colour).mix(0.25).filled(),
                        )))?;
                        chart.draw_series(std::iter::once(PathElement::new(
                            path.iter().map(|q| (q.x, q.y)).collect::<Vec<_>>(),
                            rgba(&o.colour).stroke_width(2),
                        )))?;
                        path.last().copied().unwrap_or(start)
                    }
                    None => start,
                };
                let corners = rectangle(&at, o.half_extents);
                chart.draw_series(std::iter::once(Polygon::new(
                    corners.clone(),
                    rgba(&o.colour).filled(),
                )))?;
                chart.draw_series(std::iter::once(PathElement::new(
                    closed(corners),
                    BLACK.stroke_width(1),
                )))?;
            }
            let t = &s.target;
            chart.draw_series(std::iter::once(Polygon::new(
                circle(t.position[0], t.position[1], t.radius),
                rgba(&t.colour).filled(),
            )))?;
            let reach = self.world.episode.target_reached_distance;
            if reach > t.radius {
                chart.draw_series(std::iter::once(PathElement::new(
                    closed(circle(t.position[0], t.position[1], reach)),
                    rgba(&t.colour).stroke_width(1),
                )))?;
            }
        }
        let start = ep.trajectory[0];
        let (sx, sy, st) = match &p.scenario {
            Ok(s) => (s.start.x, s.start.y, s.start.theta),
            Err(_) => (
                f64::from(start[0]),
                f64::from(start[1]),
                f64::from(start[2]),
            ),
        };
        pose(&mut chart, (sx, sy, st), r, START)?;
        let path: Vec<(f64, f64)> = ep
            .trajectory
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .map(|p| (f64::from(p[0]), f64::from(p[1])))
            .collect();
        chart.draw_series(std::iter::once(PathElement::new(
            path,
            PATH.stroke_width(2),
        )))?;
        let last = ep.trajectory[ep.trajectory.len() - 1];
        pose(
            &mut chart,
            (f64::from(last[0]), f64::from(last[1]), f64::from(last[2])),
            r,
            END,
        )
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The robot's footprint and a heading tick of one footprint radius.
fn pose<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    (x, y, theta): (f64, f64, f64),
    r: f64,
    colour: RGBColor,
) -> DrawResult<DB> {
    chart.draw_series(std::iter::once(PathElement::new(
        closed(circle(x, y, r)),
        colour.stroke_width(2),
    )))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![
            (x, y),
            (x + 1.6 * r * theta.cos(), y + 1.6 * r * theta.sin()),
        ],
        colour.stroke_width(2),
    )))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ep(i: u32, o: Option<Outcome>) -> EpisodeRecord {
        EpisodeRecord {
            episode: i,
            scenario_seed: None,
            outcome: o,
            duration: 1.0,
            path_length: 1.0,
            straight_line_distance: 1.0,
            trajectory: vec![[0.0; 3]],
        }
    }

    #[test]
    fn spread_keeps_first_and_last() {
        assert_eq!(spread(3, 6), vec![0, 1, 2]);
        assert_eq!(spread(11, 6), vec![0, 2, 4, 6, 8, 10]);
        assert_eq!(spread(100, 6), vec![0, 20, 40, 59, 79, 99]);
    }

    #[test]
    fn test_panels_show_every_outcome() {
        let mut eps: Vec<EpisodeRecord> = (0..100).map(|i| ep(i, Some(Outcome::Reached))).collect();
        eps[33].outcome = Some(Outcome::Collided);
        eps[51].outcome = Some(Outcome::TimedOut);
        let refs: Vec<&EpisodeRecord> = eps.iter().collect();
        let picks = choose(&refs, Phase::Test);
        assert_eq!(picks.len(), PANELS);
        assert!(picks.contains(&33) && picks.contains(&51), "{picks:?}");
        assert!(
            picks
                .iter()
                .any(|&i| eps[i].outcome == Some(Outcome::Reached))
        );
        // Training keeps the even spread.
        assert_eq!(choose(&refs, Phase::Train), spread(100, PANELS));
    }

    #[test]
    fn a_lone_success_among_failures_is_shown() {
        let mut eps: Vec<EpisodeRecord> =
            (0..100).map(|i| ep(i, Some(Outcome::TimedOut))).collect();
        eps[7].outcome = Some(Outcome::Reached);
        let refs: Vec<&EpisodeRecord> = eps.iter().collect();
        let picks = choose(&refs, Phase::Test);
        assert!(picks.contains(&7), "{picks:?}");
        assert_eq!(picks.len(), PANELS);
    }
}
