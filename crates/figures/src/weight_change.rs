//! The weight change at the first target reward (paper Figure 8): Δw =
//! after − before as a pre × post heatmap with the group blocks marked,
//! and the mean Δw of each connection group as bars (Table 3's colours).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use snn_nav_experiment::{Block, WeightChange};

use crate::render::{DrawResult, Plot};
use crate::style::{anchored, font, num, order_groups, tick, title};

/// Colour levels on each side of zero (the heatmap is quantised to them, so
/// runs of equal cells merge into one rectangle and the SVG stays small).
const LEVELS: i32 = 12;

pub(crate) struct Change<'a> {
    heading: String,
    pre: u32,
    post: u32,
    dw: Vec<f64>,
    scale: f64,
    pre_groups: &'a [Block],
    post_groups: &'a [Block],
    /// `(label, colour, mean Δw)` per connection group.
    bars: Vec<(String, RGBColor, f64)>,
}

pub(crate) fn build<'a>(
    change: Option<&'a WeightChange>,
    controller: &str,
) -> Result<Change<'a>, String> {
    let c = change.ok_or(
        "no weight change at a first target reward (no target reached in training, or a controller without plastic weights)",
    )?;
    let (b, a) = (&c.before, &c.after);
    let n = b.pre as usize * b.post as usize;
    if b.pre == 0 || b.post == 0 {
        return Err("the weight matrix at the first reward is empty".into());
    }
    if (a.pre, a.post) != (b.pre, b.post) || b.w.len() != n || a.w.len() != n {
        return Err(format!(
            "the weight matrices at the first reward disagree in shape (before {}x{} with {} weights, after {}x{} with {})",
            b.pre,
            b.post,
            b.w.len(),
            a.pre,
            a.post,
            a.w.len()
        ));
    }
    let dw: Vec<f64> = a.w.iter().zip(&b.w).map(|(x, y)| x - y).collect();
    let max = dw
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = if max > 0.0 { max } else { 1.0 };
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for p in &b.pre_groups {
        for q in &b.post_groups {
            groups.push((&p.name, &q.name));
        }
    }
    let block = |name: &str, blocks: &'a [Block]| blocks.iter().find(|g| g.name == name);
    let bars = order_groups(&groups)
        .into_iter()
        .filter_map(|((p, q), colour)| {
            let (bp, bq) = (block(p, &b.pre_groups)?, block(q, &b.post_groups)?);
            let mut sum = 0.0;
            let mut count = 0usize;
            for i in bp.start..bp.start.saturating_add(bp.len).min(b.pre) {
                for j in bq.start..bq.start.saturating_add(bq.len).min(b.post) {
                    let v = dw[(i * b.post + j) as usize];
                    if v.is_finite() {
                        sum += v;
                        count += 1;
                    }
                }
            }
            (count > 0).then(|| (format!("{p}->{q}"), colour, sum / count as f64))
        })
        .collect();
    Ok(Change {
        heading: format!(
            "Weight change at the first target reward, {controller}: t = {} s, \u{394}w over the {} s after",
            num(c.t),
            num(c.window)
        ),
        pre: b.pre,
        post: b.post,
        dw,
        scale,
        pre_groups: &b.pre_groups,
        post_groups: &b.post_groups,
        bars,
    })
}

/// The diverging colour of level `k` in `-LEVELS..=LEVELS`: blue below
/// zero, white at zero, red above.
fn level_colour(k: i32) -> RGBColor {
    let f = f64::from(k.abs()) / f64::from(LEVELS);
    let mix = |from: u8, to: u8| (f64::from(from) + (f64::from(to) - f64::from(from)) * f) as u8;
    if k >= 0 {
        RGBColor(mix(255, 0xb2), mix(255, 0x18), mix(255, 0x2b))
    } else {
        RGBColor(mix(255, 0x21), mix(255, 0x66), mix(255, 0xac))
    }
}

fn level(v: f64, scale: f64) -> i32 {
    if !v.is_finite() {
        return 0;
    }
    ((v / scale) * f64::from(LEVELS))
        .round()
        .clamp(-f64::from(LEVELS), f64::from(LEVELS)) as i32
}

impl Plot for Change<'_> {
    fn size(&self) -> (u32, u32) {
        (1400, 680)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = title(root, &self.heading, 28.0)?;
        let (w, _) = body.dim_in_pixel();
        let (left, right) = body.split_horizontally(w * 3 / 5);
        self.heatmap(&left)?;
        self.bars(&right)
    }
}

impl Change<'_> {
    fn heatmap<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (w, _) = area.dim_in_pixel();
        let (map, bar) = area.split_horizontally(w.saturating_sub(110));
        let (pre, post) = (f64::from(self.pre), f64::from(self.post));
        let mut chart = ChartBuilder::on(&map)
            .caption("per synapse", font(21.0))
            .margin(10)
            .margin_left(20)
            .x_label_area_size(66)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..post, 0.0..pre)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .disable_y_axis()
            .x_desc("postsynaptic (motor) neuron")
            .y_desc("presynaptic (sensory) neuron")
            .axis_desc_style(font(19.0))
            .draw()?;
        // Runs of equal level along each row become one rectangle; zero is
        // the white background.
        let mut cells = Vec::new();
        for i in 0..self.pre {
            let row = &self.dw[(i * self.post) as usize..((i + 1) * self.post) as usize];
            let mut j = 0usize;
            while j < row.len() {
                let k = level(row[j], self.scale);
                let mut e = j + 1;
                while e < row.len() && level(row[e], self.scale) == k {
                    e += 1;
                }
                if k != 0 {
                    cells.push(Rectangle::new(
                        [(j as f64, f64::from(i)), (e as f64, f64::from(i + 1))],
                        level_colour(k).filled(),
                    ));
                }
                j = e;
            }
        }
        chart.draw_series(cells)?;
        // Group blocks: boundaries and names.
        let base = map.get_base_pixel();
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        for g in self.post_groups {
            let x = f64::from(g.start);
            if g.start > 0 {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(x, 0.0), (x, pre)],
                    BLACK.stroke_width(2),
                )))?;
            }
            let (px, _) = chart.backend_coord(&(x + 0.5 * f64::from(g.len), 0.0));
            map.draw_text(
                &g.name,
                &anchored(18.0, HPos::Center, VPos::Top),
                (px - base.0, yr.end - base.1 + 8),
            )?;
        }
        for g in self.pre_groups {
            let y = f64::from(g.start);
            if g.start > 0 {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(0.0, y), (post, y)],
                    BLACK.stroke_width(2),
                )))?;
            }
            let (_, py) = chart.backend_coord(&(0.0, y + 0.5 * f64::from(g.len)));
            map.draw_text(
                &g.name,
                &anchored(18.0, HPos::Right, VPos::Center),
                (xr.start - base.0 - 8, py - base.1),
            )?;
        }
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (post, 0.0), (post, pre), (0.0, pre), (0.0, 0.0)],
            BLACK.stroke_width(1),
        )))?;
        // Colour bar, as tall as the map.
        let bar_base = bar.get_base_pixel();
        let (top, bottom) = (yr.start - bar_base.1, yr.end - bar_base.1);
        let x0 = 14;
        let steps = 2 * LEVELS + 1;
        let h = f64::from(bottom - top) / f64::from(steps);
        for s in 0..steps {
            let k = LEVELS - s;
            let y0 = top + (f64::from(s) * h) as i32;
            let y1 = top + (f64::from(s + 1) * h) as i32;
            bar.draw(&Rectangle::new(
                [(x0, y0), (x0 + 20, y1)],
                level_colour(k).filled(),
            ))?;
        }
        bar.draw(&Rectangle::new(
            [(x0, top), (x0 + 20, bottom)],
            BLACK.stroke_width(1),
        ))?;
        let label = anchored(15.0, HPos::Left, VPos::Center);
        for (v, y) in [
            (self.scale, top + (h / 2.0) as i32),
            (0.0, (top + bottom) / 2),
            (-self.scale, bottom - (h / 2.0) as i32),
        ] {
            bar.draw(&PathElement::new(vec![(x0 + 20, y), (x0 + 25, y)], BLACK))?;
            let text = if v == 0.0 {
                "0".to_string()
            } else {
                format!("{v:+.2}")
            };
            bar.draw_text(&text, &label, (x0 + 28, y))?;
        }
        bar.draw_text(
            "\u{394}w",
            &anchored(18.0, HPos::Center, VPos::Bottom),
            (x0 + 10, top - 6),
        )
    }

    fn bars<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let n = self.bars.len().max(1) as f64;
        let (lo, hi) = self
            .bars
            .iter()
            .fold((0.0f64, 0.0f64), |(a, b), (_, _, v)| (a.min(*v), b.max(*v)));
        let span = (hi - lo).max(1e-6);
        let (lo, hi) = (
            if lo < 0.0 { lo - 0.25 * span } else { 0.0 },
            if hi > 0.0 { hi + 0.25 * span } else { 0.0 },
        );
        let (lo, hi) = if hi - lo <= 0.0 {
            (-1.0, 1.0)
        } else {
            (lo, hi)
        };
        let mut chart = ChartBuilder::on(area)
            .caption("mean per connection group", font(21.0))
            .margin(10)
            .margin_right(30)
            .x_label_area_size(66)
            .y_label_area_size(90)
            .build_cartesian_2d(lo..hi, 0.0..n)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .x_labels(6)
            .x_label_formatter(&|v| tick(*v, hi - lo))
            .label_style(font(15.0))
            .axis_desc_style(font(19.0))
            .x_desc("mean \u{394}w")
            .draw()?;
        let base = area.get_base_pixel();
        let (xr, _) = chart.plotting_area().get_pixel_range();
        for (k, (label, colour, v)) in self.bars.iter().enumerate() {
            // First group at the top.
            let y = n - 1.0 - k as f64;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(0.0, y + 0.15), (*v, y + 0.85)],
                colour.filled(),
            )))?;
            let (px, py) = chart.backend_coord(&(*v, y + 0.5));
            let (h, dx) = if *v < 0.0 {
                (HPos::Right, -6)
            } else {
                (HPos::Left, 6)
            };
            area.draw_text(
                &format!("{v:+.3}"),
                &anchored(15.0, h, VPos::Center),
                (px - base.0 + dx, py - base.1),
            )?;
            area.draw_text(
                label,
                &anchored(17.0, HPos::Right, VPos::Center),
                (xr.start - base.0 - 8, py - base.1),
            )?;
        }
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (0.0, n)],
            BLACK.stroke_width(1),
        )))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_symmetric_and_clamped() {
        assert_eq!(level(0.0, 1.0), 0);
        assert_eq!(level(1.0, 1.0), LEVELS);
        assert_eq!(level(-5.0, 1.0), -LEVELS);
        assert_eq!(level(f64::NAN, 1.0), 0);
        assert_eq!(level_colour(0), RGBColor(255, 255, 255));
    }
}
