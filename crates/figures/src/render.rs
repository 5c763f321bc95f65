//! Drawing one figure on both backends and writing the files.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use ab_glyph::FontRef;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::text::Typeset;
use crate::{FigureError, FigureOutcome};

/// What a figure's drawing returns.
pub(crate) type DrawResult<DB> =
    Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Plot {
    /// Size in pixels (the SVG's size in user units).
    fn size(&self) -> (u32, u32);
    /// Draws onto `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// Draws `plot` (or records why it is skipped) as `dir/NAME.png` and
/// `dir/NAME.svg`.
pub(crate) fn emit<P: Plot>(
    font: &FontRef<'static>,
    dir: &Path,
    name: &'static str,
    plot: Result<P, String>,
) -> Result<FigureOutcome, FigureError> {
    let plot = match plot {
        Ok(p) => p,
        Err(reason) => return Ok(FigureOutcome::Skipped { name, reason }),
    };
    let png = dir.join(format!("{name}.png"));
    let svg = dir.join(format!("{name}.svg"));
    write_png(&plot, font, &png)?;
    write_svg(&plot, font, &svg)?;
    Ok(FigureOutcome::Written { name, png, svg })
}

fn draw_err(path: &Path) -> impl Fn(String) -> FigureError + '_ {
    move |message| FigureError::Draw {
        path: path.to_path_buf(),
        message,
    }
}

fn draw_on<DB: DrawingBackend, P: Plot>(
    root: DrawingArea<DB, Shift>,
    plot: &P,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    plot.draw(&root).map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

fn write_png<P: Plot>(plot: &P, font: &FontRef<'static>, path: &Path) -> Result<(), FigureError> {
    let (w, h) = plot.size();
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    draw_on(
        Typeset::new(
            BitMapBackend::with_buffer(&mut buf, (w, h)),
            font.clone(),
            true,
        )
        .into_drawing_area(),
        plot,
    )
    .map_err(draw_err(path))?;
    let write = |source| FigureError::Write {
        path: path.to_path_buf(),
        source,
    };
    let encode = |e: png::EncodingError| match e {
        png::EncodingError::IoError(source) => write(source),
        e => FigureError::Encode {
            path: path.to_path_buf(),
            message: e.to_string(),
        },
    };
    let file = File::create(path).map_err(write)?;
    let mut enc = png::Encoder::new(BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(encode)?;
    writer.write_image_data(&buf).map_err(encode)?;
    writer.finish().map_err(encode)
}

fn write_svg<P: Plot>(plot: &P, font: &FontRef<'static>, path: &Path) -> Result<(), FigureError> {
    let mut text = String::new();
    draw_on(
        Typeset::new(
            SVGBackend::with_string(&mut text, plot.size()),
            font.clone(),
            false,
        )
        .into_drawing_area(),
        plot,
    )
    .map_err(draw_err(path))?;
    std::fs::write(path, text).map_err(|source| FigureError::Write {
        path: PathBuf::from(path),
        source,
    })
}
