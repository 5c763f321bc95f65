//! Colours, fonts and the legend shared by the figures.

use std::collections::BTreeSet;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use snn_nav_experiment::ExperimentResult;
use snn_nav_world::Rgba;

use crate::font::FAMILY;
use crate::render::DrawResult;

/// The ten-colour categorical palette Table 3 names (blue, orange, green,
/// red, purple, brown, pink, gray, olive, cyan).
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];

/// The paper's Table 3: connection group and its line colour in Figure 9.
pub(crate) const TABLE3: [(&str, &str); 8] = [
    ("tarL", "MR"),
    ("tarL", "ML"),
    ("tarR", "MR"),
    ("tarR", "ML"),
    ("obsL", "MR"),
    ("obsL", "ML"),
    ("obsR", "MR"),
    ("obsR", "ML"),
];

/// The colour of the connection group `pre -> post` in the paper's Figure 9
/// (Table 3: tarL->MR blue, tarL->ML orange, tarR->MR green, tarR->ML red,
/// obsL->MR purple, obsL->ML brown, obsR->MR pink, obsR->ML gray), `None`
/// for a group Table 3 does not list.
pub fn table3_colour(pre: &str, post: &str) -> Option<RGBColor> {
    TABLE3
        .iter()
        .position(|&(a, b)| a == pre && b == post)
        .map(|i| PALETTE[i])
}

/// The groups in Table 3's order, then any others in their given order,
/// each with its colour (others take olive, cyan, then darker shades).
pub(crate) fn order_groups<'a>(
    groups: &[(&'a str, &'a str)],
) -> Vec<((&'a str, &'a str), RGBColor)> {
    let mut out: Vec<((&str, &str), RGBColor)> = TABLE3
        .iter()
        .filter_map(|&(p, q)| {
            groups
                .iter()
                .find(|&&(a, b)| a == p && b == q)
                .map(|&g| (g, table3_colour(p, q).unwrap_or(BLACK)))
        })
        .collect();
    let mut extra = 0usize;
    for &g in groups {
        if table3_colour(g.0, g.1).is_none() && !out.iter().any(|(h, _)| *h == g) {
            let base = PALETTE[8 + extra % 2];
            let k = (extra / 2) as f64;
            let shade = |c: u8| (f64::from(c) / (1.0 + 0.5 * k)) as u8;
            out.push((g, RGBColor(shade(base.0), shade(base.1), shade(base.2))));
            extra += 1;
        }
    }
    out
}

/// A world colour as a plotters colour (alpha kept).
pub(crate) fn rgba(c: &Rgba) -> RGBAColor {
    let u = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    RGBAColor(u(c.r), u(c.g), u(c.b), f64::from(c.a.clamp(0.0, 1.0)))
}

/// The figures' font at `size` pixels.
pub(crate) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font())
}

/// `font(size)` anchored at `(h, v)`.
pub(crate) fn anchored(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    font(size).pos(Pos::new(h, v))
}

/// A figure-wide title at the top of `root`; returns the area below it.
pub(crate) fn title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.titled(text, font(size))
}

/// What a legend entry shows beside its label.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A filled square.
    Square,
    /// A filled disc.
    Disc,
    /// A circle outline with a heading tick (a robot pose).
    Pose,
    /// Nothing (a heading line in the legend).
    None,
}

/// One legend entry.
pub(crate) struct LegendItem {
    /// The text.
    pub label: String,
    /// The swatch's colour.
    pub colour: RGBAColor,
    /// The swatch.
    pub swatch: Swatch,
}

impl LegendItem {
    pub(crate) fn new(label: impl Into<String>, colour: impl Color, swatch: Swatch) -> Self {
        Self {
            label: label.into(),
            colour: colour.to_rgba(),
            swatch,
        }
    }
}

/// Draws a swatch 24 px wide centred vertically on `y`, starting at `x`.
fn swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    item: &LegendItem,
) -> DrawResult<DB> {
    let c = item.colour;
    match item.swatch {
        Swatch::None => Ok(()),
        Swatch::Line => area.draw(&PathElement::new(
            vec![(x, y), (x + 24, y)],
            c.stroke_width(2),
        )),
        Swatch::Dashed => {
            for k in 0..3 {
                area.draw(&PathElement::new(
                    vec![(x + 9 * k, y), (x + 9 * k + 6, y)],
                    c.stroke_width(2),
                ))?;
            }
            Ok(())
        }
        Swatch::Square => area.draw(&Rectangle::new(
            [(x + 5, y - 7), (x + 19, y + 7)],
            c.filled(),
        )),
        Swatch::Disc => area.draw(&Circle::new((x + 12, y), 7, c.filled())),
        Swatch::Pose => {
            area.draw(&Circle::new((x + 12, y), 7, c.stroke_width(2)))?;
            area.draw(&PathElement::new(
                vec![(x + 12, y), (x + 24, y)],
                c.stroke_width(2),
            ))
        }
    }
}

/// A vertical legend, one entry per 26 px row, from the top left of `area`.
pub(crate) fn legend_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[LegendItem],
    (x, y): (i32, i32),
) -> DrawResult<DB> {
    let style = anchored(17.0, HPos::Left, VPos::Center);
    for (k, item) in items.iter().enumerate() {
        let yk = y + 26 * k as i32;
        swatch(area, (x, yk), item)?;
        area.draw_text(&item.label, &style, (x + 32, yk))?;
    }
    Ok(())
}

/// A horizontal legend centred in `area` (one row).
pub(crate) fn legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[LegendItem],
) -> DrawResult<DB> {
    let style = anchored(17.0, HPos::Left, VPos::Center);
    let gap = 28;
    let widths: Vec<i32> = items
        .iter()
        .map(|i| {
            let (w, _) = area.estimate_text_size(&i.label, &style).unwrap_or((0, 0));
            32 + w as i32
        })
        .collect();
    let total: i32 = widths.iter().sum::<i32>() + gap * (items.len() as i32 - 1).max(0);
    let (w, h) = area.dim_in_pixel();
    let mut x = (w as i32 - total).max(0) / 2;
    let y = h as i32 / 2;
    for (item, wi) in items.iter().zip(widths) {
        swatch(area, (x, y), item)?;
        area.draw_text(&item.label, &style, (x + 32, y))?;
        x += wi + gap;
    }
    Ok(())
}

/// The motor (postsynaptic) group names of `result`: the `post` side of its
/// weight groups and of its weight matrices.
pub(crate) fn motor_groups(result: &ExperimentResult) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for phase in [&result.train, &result.test] {
        for s in &phase.weights {
            out.extend(s.groups.iter().map(|(_, post, _)| post.clone()));
        }
        if let Some(c) = &phase.first_reward {
            for m in [&c.before, &c.after] {
                out.extend(m.post_groups.iter().map(|b| b.name.clone()));
            }
        }
    }
    out
}

/// A tick label for an axis spanning `span`: enough decimals for ticks
/// about a fifth of it apart, and never `-0`.
pub(crate) fn tick(v: f64, span: f64) -> String {
    let step = (span.abs() / 5.0).max(1e-12);
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A short number for titles: `35.8`, `0.12`, `1200`.
pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 || a == 0.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_enough_decimals_and_no_negative_zero() {
        assert_eq!(tick(-1e-17, 0.5), "0.0");
        assert_eq!(tick(0.25, 0.5), "0.2");
        assert_eq!(tick(0.12, 0.05), "0.12");
        assert_eq!(tick(200.0, 1000.0), "200");
        assert_eq!(tick(-0.1, 0.5), "-0.1");
    }

    #[test]
    fn table3_order_and_colours() {
        assert_eq!(table3_colour("tarL", "MR"), Some(PALETTE[0]));
        assert_eq!(table3_colour("obsR", "ML"), Some(PALETTE[7]));
        assert_eq!(table3_colour("x", "ML"), None);
        let groups = [("obsR", "ML"), ("extra", "M"), ("tarL", "MR")];
        let order = order_groups(&groups);
        assert_eq!(order[0], (("tarL", "MR"), PALETTE[0]));
        assert_eq!(order[1], (("obsR", "ML"), PALETTE[7]));
        assert_eq!(order[2].0, ("extra", "M"));
    }
}
