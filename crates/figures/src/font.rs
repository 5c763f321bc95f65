//! The one font every figure uses, compiled in. [`crate::text`] sets all
//! text with it; it is also registered with plotters' `ab_glyph` backend
//! under the family plotters asks for by default (`sans-serif`), for the
//! few measurements plotters makes without asking the backend. No text
//! depends on the machine's fonts.

use std::sync::OnceLock;

use ab_glyph::FontRef;
use plotters::style::{FontStyle, register_font};

use crate::FigureError;

/// The vendored font's file name (in `fonts/`).
pub(crate) const FONT_NAME: &str = "DejaVuSans.ttf";

/// DejaVu Sans 2.37, unmodified (Bitstream Vera licence, `fonts/LICENSE`).
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The family name the figures use, and plotters' default for labels.
pub(crate) const FAMILY: &str = "sans-serif";

/// The parsed font, registered with plotters on first use.
pub(crate) fn font() -> Result<FontRef<'static>, FigureError> {
    static FONT_REF: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT_REF
        .get_or_init(|| {
            // Every style falls back to Normal, so bold and italic text
            // renders (upright) with the same file.
            register_font(FAMILY, FontStyle::Normal, FONT).ok()?;
            FontRef::try_from_slice(FONT).ok()
        })
        .clone()
        .ok_or(FigureError::Font { name: FONT_NAME })
}
