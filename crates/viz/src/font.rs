//! Text without system fonts: plotters' `ab_glyph` text renderer with the
//! DejaVu Sans file shipped in `assets/` (Bitstream Vera licence, beside
//! it), registered once for the family every figure uses.  No fontconfig
//! or freetype is needed on the machine that draws.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::error::VizError;

/// The family name figures ask for.
pub(crate) const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the font the first time; later calls only report.
pub(crate) fn ensure() -> Result<(), VizError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok { Ok(()) } else { Err(VizError::Font) }
}
