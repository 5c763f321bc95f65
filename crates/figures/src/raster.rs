//! Spike rasters of the sensory and motor neurons (paper Figures 6C, 7C):
//! sensory groups at the bottom, motor groups above, each group's name on
//! the y axis.

use std::collections::BTreeSet;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use snn_nav_experiment::RasterRecord;

use crate::render::{DrawResult, Plot};
use crate::style::{anchored, font, num, title};

const TARGET: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const OBSTACLE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
const MOTOR: RGBColor = RGBColor(0x20, 0x20, 0x20);
const OTHER: RGBColor = RGBColor(0x7f, 0x7f, 0x7f);

/// A group's rows after reordering.
struct Band {
    name: String,
    /// Original first row and count.
    start: u32,
    len: u32,
    /// First row on the plot (0 at the bottom).
    at: u32,
    motor: bool,
    colour: RGBColor,
}

pub(crate) struct Raster<'a> {
    heading: String,
    record: &'a RasterRecord,
    bands: Vec<Band>,
    rows: u32,
    t: (f64, f64),
}

fn colour_of(name: &str, motor: bool) -> RGBColor {
    if motor {
        MOTOR
    } else if name.starts_with("tar") {
        TARGET
    } else if name.starts_with("obs") {
        OBSTACLE
    } else {
        OTHER
    }
}

pub(crate) fn build<'a>(
    record: Option<&'a RasterRecord>,
    motor: &BTreeSet<String>,
    controller: &str,
    phase: &str,
) -> Result<Raster<'a>, String> {
    let record = record.ok_or_else(|| {
        format!(
            "no {phase} spike raster recorded (a controller without neurons, or record.raster_seconds = 0)"
        )
    })?;
    if record.groups.is_empty() {
        return Err(format!("the {phase} spike raster has no neuron groups"));
    }
    // Rows index a table: refuse absurd blocks rather than allocate them.
    const MAX_ROWS: u32 = 1 << 22;
    let total = record.groups.iter().try_fold(0u32, |n, g| {
        g.start.checked_add(g.len).filter(|&e| e <= MAX_ROWS)?;
        n.checked_add(g.len).filter(|&n| n <= MAX_ROWS)
    });
    if total.is_none() {
        return Err(format!(
            "the {phase} spike raster's neuron groups exceed {MAX_ROWS} rows"
        ));
    }
    // Without weight groups to say which are motor, take the paper's names
    // (ML, MR: a capital M then a capital letter).
    let is_motor = |name: &str| {
        if motor.is_empty() {
            let b = name.as_bytes();
            b.len() >= 2 && b[0] == b'M' && b[1].is_ascii_uppercase()
        } else {
            motor.contains(name)
        }
    };
    let mut bands: Vec<Band> = record
        .groups
        .iter()
        .map(|g| {
            let m = is_motor(&g.name);
            Band {
                name: g.name.clone(),
                start: g.start,
                len: g.len,
                at: 0,
                motor: m,
                colour: colour_of(&g.name, m),
            }
        })
        .collect();
    // Sensory first (bottom), then motor; recorded order within each.
    bands.sort_by_key(|b| b.motor);
    let mut at = 0;
    for b in &mut bands {
        b.at = at;
        at += b.len;
    }
    let t0 = if record.t0.is_finite() {
        record.t0
    } else {
        0.0
    };
    let last = record
        .spikes
        .iter()
        .map(|s| f64::from(s.0) * 1e-3)
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    let dur = if record.duration.is_finite() && record.duration > 0.0 {
        record.duration
    } else {
        last.max(1e-3)
    };
    let mut heading = format!(
        "Spike raster, {phase}, {controller}: {} s from t = {} s, {} spikes",
        num(dur),
        num(t0),
        record.spikes.len()
    );
    if record.dropped > 0 {
        heading.push_str(&format!(
            " ({} more dropped: recorder full)",
            record.dropped
        ));
    }
    Ok(Raster {
        heading,
        record,
        bands,
        rows: at.max(1),
        t: (t0, t0 + dur),
    })
}

impl Plot for Raster<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 760)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = title(root, &self.heading, 28.0)?;
        let rows = f64::from(self.rows);
        let mut chart = ChartBuilder::on(&body)
            .margin(14)
            .margin_left(24)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(self.t.0..self.t.1, 0.0..rows)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .label_style(font(16.0))
            .axis_desc_style(font(20.0))
            .x_desc("time (s)")
            .draw()?;
        // Group separators and names.
        let (x_px, _) = chart.plotting_area().get_pixel_range();
        let base = body.get_base_pixel();
        for b in &self.bands {
            let y = f64::from(b.at);
            if b.at > 0 {
                let style = if self.bands.iter().any(|o| o.motor && o.at == b.at)
                    && self.bands.iter().any(|o| !o.motor && o.at + o.len == b.at)
                {
                    BLACK.stroke_width(2)
                } else {
                    BLACK.mix(0.35).stroke_width(1)
                };
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(self.t.0, y), (self.t.1, y)],
                    style,
                )))?;
            }
            let (_, py) = chart.backend_coord(&(self.t.0, y + 0.5 * f64::from(b.len)));
            body.draw_text(
                &b.name,
                &anchored(18.0, HPos::Right, VPos::Center).color(&b.colour),
                (x_px.start - base.0 - 8, py - base.1),
            )?;
        }
        // The sensory / motor brackets, rotated, left of the names.
        let side = |motor: bool| {
            let mine: Vec<&Band> = self.bands.iter().filter(|b| b.motor == motor).collect();
            let lo = mine.iter().map(|b| b.at).min()?;
            let hi = mine.iter().map(|b| b.at + b.len).max()?;
            Some((f64::from(lo), f64::from(hi)))
        };
        for (motor, label) in [(false, "sensory"), (true, "motor")] {
            if let Some((lo, hi)) = side(motor) {
                let (_, p_lo) = chart.backend_coord(&(self.t.0, lo));
                let (_, p_hi) = chart.backend_coord(&(self.t.0, hi));
                let x = x_px.start - base.0 - 66;
                body.draw(&PathElement::new(
                    vec![(x + 8, p_lo - base.1 - 2), (x + 8, p_hi - base.1 + 2)],
                    BLACK.stroke_width(1),
                ))?;
                let style =
                    anchored(18.0, HPos::Center, VPos::Center).transform(FontTransform::Rotate270);
                body.draw_text(label, &style, (x, (p_lo + p_hi) / 2 - base.1))?;
            }
        }
        // Spikes: a tick 0.8 rows tall per spike.
        let mut at = vec![None; 0];
        for b in &self.bands {
            let end = (b.start + b.len) as usize;
            if at.len() < end {
                at.resize(end, None);
            }
            for k in 0..b.len {
                at[(b.start + k) as usize] = Some((b.at + k, b.colour));
            }
        }
        let t0 = self.t.0;
        let ticks = self.record.spikes.iter().filter_map(|&(t_ms, row)| {
            let (y, c) = at.get(row as usize).copied().flatten()?;
            let t = t0 + f64::from(t_ms) * 1e-3;
            let y = f64::from(y);
            Some(PathElement::new(
                vec![(t, y + 0.1), (t, y + 0.9)],
                c.stroke_width(1),
            ))
        });
        chart.draw_series(ticks)?;
        Ok(())
    }
}
