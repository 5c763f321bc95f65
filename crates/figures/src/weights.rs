//! Group mean weights over training time (paper Figure 9, Table 3's
//! labels and colours).

use plotters::coord::Shift;
use plotters::prelude::*;
use snn_nav_experiment::PhaseResult;

use crate::render::{DrawResult, Plot};
use crate::style::{LegendItem, Swatch, font, legend_column, num, order_groups, title};

struct Series {
    label: String,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
}

pub(crate) struct Weights {
    heading: String,
    series: Vec<Series>,
    t_max: f64,
    y: (f64, f64),
    first_reward: Option<f64>,
}

pub(crate) fn build(train: &PhaseResult, controller: &str) -> Result<Weights, String> {
    if train.weights.is_empty() {
        return Err(if train.episodes.is_empty() {
            "no training phase (a controller that does not learn)".into()
        } else {
            "no group mean weights recorded in training (a controller without weights)".into()
        });
    }
    // Every group seen in any sample, Table 3's first.
    let mut names: Vec<(&str, &str)> = Vec::new();
    for s in &train.weights {
        for (pre, post, _) in &s.groups {
            if !names.contains(&(pre.as_str(), post.as_str())) {
                names.push((pre, post));
            }
        }
    }
    let series: Vec<Series> = order_groups(&names)
        .into_iter()
        .map(|((pre, post), colour)| Series {
            label: format!("{pre}->{post}"),
            colour,
            points: train
                .weights
                .iter()
                .filter_map(|s| {
                    s.groups
                        .iter()
                        .find(|(a, b, _)| a == pre && b == post)
                        .map(|&(_, _, m)| (s.t, m))
                        .filter(|&(t, m)| t.is_finite() && m.is_finite())
                })
                .collect(),
        })
        .collect();
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return Err("the recorded group mean weights are not finite".into());
    }
    let span = (hi - lo).max(0.1);
    // From 0 (or below), as Figure 9, a little below so a trace at 0 shows.
    let y0 = lo.min(0.0) - 0.02 * span;
    let y = (y0, hi + 0.05 * span);
    let t_max = train
        .weights
        .iter()
        .map(|s| s.t)
        .chain([train.sim_seconds])
        .filter(|t| t.is_finite())
        .fold(1e-3, f64::max);
    Ok(Weights {
        heading: format!(
            "Mean synaptic weight per sensor->motor group during training, {controller}"
        ),
        series,
        t_max,
        y,
        first_reward: train.first_reward.as_ref().map(|c| c.t),
    })
}

impl Plot for Weights {
    fn size(&self) -> (u32, u32) {
        (1200, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = title(root, &self.heading, 28.0)?;
        let (w, _) = body.dim_in_pixel();
        let (plot, side) = body.split_horizontally(w.saturating_sub(230));
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..self.t_max, self.y.0..self.y.1)?;
        chart
            .configure_mesh()
            .light_line_style(BLACK.mix(0.04))
            .bold_line_style(BLACK.mix(0.12))
            .label_style(font(16.0))
            .axis_desc_style(font(20.0))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .x_desc("training time (s)")
            .y_desc("mean synaptic weight")
            .draw()?;
        for s in &self.series {
            chart.draw_series(std::iter::once(PathElement::new(
                s.points.clone(),
                s.colour.stroke_width(2),
            )))?;
        }
        let mut items: Vec<LegendItem> = self
            .series
            .iter()
            .map(|s| LegendItem::new(s.label.clone(), s.colour, Swatch::Line))
            .collect();
        if let Some(t) = self.first_reward.filter(|t| *t <= self.t_max) {
            chart.draw_series(DashedLineSeries::new(
                [(t, self.y.0), (t, self.y.1)],
                6,
                5,
                BLACK.mix(0.6).stroke_width(1),
            ))?;
            items.push(LegendItem::new(
                format!("first reward ({} s)", num(t)),
                BLACK.mix(0.6),
                Swatch::Dashed,
            ));
        }
        legend_column(&side, &items, (8, 24))
    }
}
