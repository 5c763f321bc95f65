//! Text set with the vendored font, the same way on both backends.
//!
//! plotters 0.3.7's `ab_glyph` renderer places each glyph's bounding box,
//! not its origin, at the pen position (so "obstacle" reads "obsta cle")
//! and sizes glyphs 1.24 times larger than the SVG backend's `font-size`.
//! [`Typeset`] wraps a backend and measures every string itself (the
//! advances and kerning of DejaVu Sans at plotters' em of `size / 1.24`),
//! and on bitmaps also rasterises the glyphs at their proper origins. The
//! SVG keeps its `<text>` elements, laid out with the same measurements.
//! On bitmaps it also draws wide paths segment by segment (see
//! [`Typeset::draw_path`]).

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont, point};
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// plotters' ratio of a text style's size to the font's em.
const SIZE_PER_EM: f64 = 1.24;

/// A backend whose text is measured (and, with `rasterise`, drawn) from
/// `font`.
pub(crate) struct Typeset<B> {
    inner: B,
    font: FontRef<'static>,
    rasterise: bool,
}

impl<B> Typeset<B> {
    /// Wraps `inner`; `rasterise`: draw glyphs as pixels (bitmaps) rather
    /// than pass the text on (vector backends).
    pub(crate) fn new(inner: B, font: FontRef<'static>, rasterise: bool) -> Self {
        Self {
            inner,
            font,
            rasterise,
        }
    }
}

/// The scale at which `font`'s em is `size / 1.24` pixels.
fn scale(font: &FontRef<'static>, size: f64) -> PxScale {
    let em = size / SIZE_PER_EM;
    let upem = f64::from(font.units_per_em().unwrap_or(2048.0));
    PxScale::from((em * f64::from(font.height_unscaled()) / upem) as f32)
}

/// Pen positions of each glyph and the total advance.
fn layout(font: &FontRef<'static>, s: PxScale, text: &str) -> (Vec<(GlyphId, f32)>, f32) {
    let sf = font.as_scaled(s);
    let mut caret = 0.0f32;
    let mut prev: Option<GlyphId> = None;
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = sf.glyph_id(c);
        if let Some(p) = prev {
            caret += sf.kern(p, id);
        }
        out.push((id, caret));
        caret += sf.h_advance(id);
        prev = Some(id);
    }
    (out, caret)
}

/// Width and height (ascent − descent) of `text` at `size`.
pub(crate) fn measure(font: &FontRef<'static>, size: f64, text: &str) -> (u32, u32) {
    let s = scale(font, size);
    let sf = font.as_scaled(s);
    let (_, w) = layout(font, s, text);
    (w.ceil() as u32, (sf.ascent() - sf.descent()).ceil() as u32)
}

impl<B: DrawingBackend> DrawingBackend for Typeset<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.rasterise || style.stroke_width() <= 1 {
            return self.inner.draw_path(path, style);
        }
        // The bitmap rasteriser outlines a wide path as one polygon with
        // mitred joins, which shoot far out at sharp reversals (a jagged
        // weight trace draws spikes across the figure): draw each segment
        // on its own instead.
        let mut prev: Option<BackendCoord> = None;
        for p in path {
            if let Some(q) = prev {
                self.inner.draw_path([q, p], style)?;
            }
            prev = Some(p);
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        Ok(measure(&self.font, style.size(), text))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.rasterise {
            return self.inner.draw_text(text, style, pos);
        }
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let s = scale(&self.font, style.size());
        let sf = self.font.as_scaled(s);
        let (glyphs, width) = layout(&self.font, s, text);
        let height = sf.ascent() - sf.descent();
        let anchor = style.anchor();
        // The text's top left relative to `pos`, before rotation.
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.inner.get_size();
        let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
        for (id, x) in glyphs {
            let g = id.with_scale_and_position(s, point(dx + x, dy + sf.ascent()));
            if let Some(o) = self.font.outline_glyph(g) {
                let b = o.px_bounds();
                o.draw(|gx, gy, c| {
                    if c > 0.0 {
                        pixels.push((b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32, c));
                    }
                });
            }
        }
        for (x, y, c) in pixels {
            let (x, y) = trans.transform(x, y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && y >= 0 && x < w as i32 && y < h as i32 {
                self.inner.draw_pixel(
                    (x, y),
                    BackendColor {
                        alpha: color.alpha * f64::from(c.min(1.0)),
                        rgb: color.rgb,
                    },
                )?;
            }
        }
        Ok(())
    }
}
