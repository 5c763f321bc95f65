//! Rolling outcome rates over the training episodes, with the testing
//! rates as horizontal reference lines.

use plotters::coord::Shift;
use plotters::prelude::*;
use snn_nav_experiment::{EpisodeRecord, PhaseResult, Rates};
use snn_nav_world::Outcome;

use crate::render::{DrawResult, Plot};
use crate::style::{LegendItem, PALETTE, Swatch, font, legend_column, title};

/// Episodes in the trailing window of each rolling rate.
pub(crate) const WINDOW: usize = 10;

const KINDS: [(Outcome, &str, RGBColor); 3] = [
    (Outcome::Reached, "reached", PALETTE[2]),
    (Outcome::Collided, "collided", PALETTE[3]),
    (Outcome::TimedOut, "timed out", PALETTE[7]),
];

pub(crate) struct Success {
    heading: String,
    /// Per outcome kind: `(episode number, rate %)`.
    rolling: Vec<Vec<(f64, f64)>>,
    n: usize,
    test: Option<Rates>,
}

/// The trailing-window rate (%) of `kind` after each episode (the first
/// `WINDOW - 1` over the episodes so far).
pub(crate) fn rolling(eps: &[&EpisodeRecord], kind: Outcome) -> Vec<(f64, f64)> {
    (0..eps.len())
        .map(|i| {
            let from = (i + 1).saturating_sub(WINDOW);
            let w = &eps[from..=i];
            let hits = w.iter().filter(|e| e.outcome == Some(kind)).count();
            ((i + 1) as f64, 100.0 * hits as f64 / w.len() as f64)
        })
        .collect()
}

pub(crate) fn build(
    train: &PhaseResult,
    test: &PhaseResult,
    controller: &str,
) -> Result<Success, String> {
    let done: Vec<&EpisodeRecord> = train
        .episodes
        .iter()
        .filter(|e| e.outcome.is_some())
        .collect();
    if done.is_empty() {
        return Err(if train.episodes.is_empty() {
            "no training phase (a controller that does not learn)".into()
        } else {
            "no completed training episode".into()
        });
    }
    let rates = test.rates();
    let heading = format!("Outcome rates during training and testing, {controller}");
    Ok(Success {
        heading,
        rolling: KINDS.iter().map(|&(k, _, _)| rolling(&done, k)).collect(),
        n: done.len(),
        test: (rates.episodes > 0).then_some(rates),
    })
}

impl Plot for Success {
    fn size(&self) -> (u32, u32) {
        (1200, 640)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = title(root, &self.heading, 28.0)?;
        let (w, _) = body.dim_in_pixel();
        let (plot, side) = body.split_horizontally(w.saturating_sub(290));
        let x = 0.5..self.n as f64 + 0.5;
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .margin_right(20)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x.clone(), -2.0..102.0)?;
        chart
            .configure_mesh()
            .light_line_style(BLACK.mix(0.04))
            .bold_line_style(BLACK.mix(0.12))
            .label_style(font(16.0))
            .axis_desc_style(font(20.0))
            .x_desc("training episode (completed)")
            .y_desc(format!("rate over the last {WINDOW} episodes (%)"))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()?;
        let mut items = Vec::new();
        for ((_, label, colour), points) in KINDS.iter().zip(&self.rolling) {
            chart.draw_series(std::iter::once(PathElement::new(
                points.clone(),
                colour.stroke_width(2),
            )))?;
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
            items.push(LegendItem::new(
                format!("training: {label}"),
                *colour,
                Swatch::Line,
            ));
        }
        if let Some(r) = &self.test {
            items.push(LegendItem::new(
                format!("over {} testing episodes:", r.episodes),
                BLACK,
                Swatch::None,
            ));
            for ((_, label, colour), v) in KINDS.iter().zip([r.reached, r.collided, r.timed_out]) {
                let v = 100.0 * v;
                chart.draw_series(DashedLineSeries::new(
                    [(x.start, v), (x.end, v)],
                    8,
                    6,
                    colour.stroke_width(2),
                ))?;
                items.push(LegendItem::new(
                    format!("testing: {label} {v:.0} %"),
                    *colour,
                    Swatch::Dashed,
                ));
            }
        }
        legend_column(&side, &items, (8, 24))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rolling_rate_uses_the_trailing_window() {
        let eps: Vec<EpisodeRecord> = (0..12)
            .map(|i| EpisodeRecord {
                episode: i,
                scenario_seed: None,
                outcome: Some(if i < 2 {
                    Outcome::Collided
                } else {
                    Outcome::Reached
                }),
                duration: 1.0,
                path_length: 1.0,
                straight_line_distance: 1.0,
                trajectory: Vec::new(),
            })
            .collect();
        let refs: Vec<&EpisodeRecord> = eps.iter().collect();
        let r = rolling(&refs, Outcome::Reached);
        assert_eq!(r[0], (1.0, 0.0));
        assert_eq!(r[2], (3.0, 100.0 / 3.0));
        assert_eq!(r[9], (10.0, 80.0));
        assert_eq!(r[11], (12.0, 100.0));
    }
}
