//! The experiment's figures, as PNG and SVG, from an [`ExperimentResult`]:
//!
//! | file stem | paper | what |
//! |---|---|---|
//! | `trajectories_train` | Fig. 6A | paths of training episodes over their scenarios |
//! | `trajectories_test` | Fig. 7A | paths of testing episodes, every outcome that occurred |
//! | `weights` | Fig. 9 | the 8 sensor→motor group mean weights over training time (Table 3 colours) |
//! | `raster_train`, `raster_test` | Figs. 6C, 7C | spike rasters of the sensory and motor neurons |
//! | `weight_change_first_reward` | Fig. 8 | Δw at the first target reward: heatmap and per-group means |
//! | `success_rate` | — | rolling outcome rates over training episodes, test rates for reference |
//!
//! A figure whose data is missing (no raster, no first reward, an untrained
//! baseline with no training episodes) is skipped, and the returned list
//! says why ([`FigureOutcome::Skipped`]); it never fails the others.
//!
//! Text never comes from system fonts: it is measured and rasterised with
//! `ab_glyph` from DejaVu Sans, compiled into this crate
//! (`fonts/DejaVuSans.ttf`, Bitstream Vera licence in `fonts/LICENSE`), so
//! the PNGs are the same on a machine with no fonts or fontconfig. The SVGs
//! are laid out with the same measurements, name the `sans-serif` family
//! and leave the glyphs to the viewer.

mod font;
mod raster;
mod render;
mod style;
mod success;
mod text;
mod trajectories;
mod weight_change;
mod weights;

use std::path::{Path, PathBuf};

use snn_nav_experiment::ExperimentResult;
use snn_nav_world::WorldConfig;

pub use style::table3_colour;

/// Every figure's file stem, in the order [`write_figures`] writes them.
pub const FIGURES: [&str; 7] = [
    "trajectories_train",
    "trajectories_test",
    "weights",
    "raster_train",
    "raster_test",
    "weight_change_first_reward",
    "success_rate",
];

/// Why the figures could not be written. Every variant names the file or
/// directory concerned.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The output directory could not be created.
    #[error("{}: cannot create the output directory: {source}", path.display())]
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Plotters failed while drawing a figure.
    #[error("{}: drawing failed: {message}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// Plotters' message.
        message: String,
    },
    /// The PNG encoder failed.
    #[error("{}: PNG encoding failed: {message}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// The vendored font did not parse (a corrupted build).
    #[error("the vendored font {name} does not parse")]
    Font {
        /// The font file's name.
        name: &'static str,
    },
}

/// What became of one figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FigureOutcome {
    /// Written as PNG and SVG.
    Written {
        /// The file stem (one of [`FIGURES`]).
        name: &'static str,
        /// `NAME.png`.
        png: PathBuf,
        /// `NAME.svg`.
        svg: PathBuf,
    },
    /// Not drawn: its data is missing.
    Skipped {
        /// The file stem (one of [`FIGURES`]).
        name: &'static str,
        /// What is missing.
        reason: String,
    },
}

impl FigureOutcome {
    /// The figure's file stem.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Written { name, .. } | Self::Skipped { name, .. } => name,
        }
    }

    /// The files written (none if skipped).
    pub fn paths(&self) -> Vec<&Path> {
        match self {
            Self::Written { png, svg, .. } => vec![png.as_path(), svg.as_path()],
            Self::Skipped { .. } => Vec::new(),
        }
    }
}

/// Every file written, in order.
pub fn written_paths(outcomes: &[FigureOutcome]) -> Vec<PathBuf> {
    outcomes
        .iter()
        .flat_map(|o| o.paths().into_iter().map(Path::to_path_buf))
        .collect()
}

/// Writes every figure of `result` into `out_dir` (created if missing) as
/// `NAME.png` and `NAME.svg`. `world` must be the world the experiment ran
/// in (with the launcher's obstacle count): the trajectory panels
/// regenerate each episode's obstacles, target and start from its scenario
/// seed, and a panel whose regenerated start does not match the recorded
/// path says so instead of drawing the wrong scenario.
///
/// Returns one [`FigureOutcome`] per entry of [`FIGURES`], in that order.
pub fn write_figures(
    result: &ExperimentResult,
    world: &WorldConfig,
    out_dir: &Path,
) -> Result<Vec<FigureOutcome>, FigureError> {
    let font = font::font()?;
    std::fs::create_dir_all(out_dir).map_err(|source| FigureError::CreateDir {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let name = &result.controller;
    let motor = style::motor_groups(result);
    let mut out = Vec::with_capacity(FIGURES.len());
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[0],
        trajectories::build(&result.train, world, name, trajectories::Phase::Train),
    )?);
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[1],
        trajectories::build(&result.test, world, name, trajectories::Phase::Test),
    )?);
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[2],
        weights::build(&result.train, name),
    )?);
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[3],
        raster::build(result.train.raster.as_ref(), &motor, name, "training"),
    )?);
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[4],
        raster::build(result.test.raster.as_ref(), &motor, name, "testing"),
    )?);
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[5],
        weight_change::build(result.train.first_reward.as_ref(), name),
    )?);
    out.push(render::emit(
        &font,
        out_dir,
        FIGURES[6],
        success::build(&result.train, &result.test, name),
    )?);
    Ok(out)
}
