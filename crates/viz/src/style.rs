//! Colours and sizes shared by every figure: the left leg blue and the
//! right orange (as the URDF's materials), so that a reader learns them
//! once; tests look for these colours to tell drawn data from a blank
//! plot.

pub use plotters::style::RGBColor;

pub const LEFT: RGBColor = RGBColor(38, 115, 204);
pub const RIGHT: RGBColor = RGBColor(217, 89, 38);
/// The trunk, planned references and other neutral data.
pub const BODY: RGBColor = RGBColor(60, 60, 72);
/// Bounds a plan must respect (friction cone, swing height).
pub const BOUND: RGBColor = RGBColor(200, 30, 60);
/// A second quantity in a panel (tangential beside normal force).
pub const ACCENT: RGBColor = RGBColor(40, 150, 90);
/// Mode boundaries and the ground.
pub const GUIDE: RGBColor = RGBColor(130, 130, 130);

pub(crate) const TITLE_SIZE: u32 = 22;
pub(crate) const HEADING_SIZE: u32 = 17;
pub(crate) const CAPTION_SIZE: u32 = 15;
pub(crate) const LABEL_SIZE: u32 = 12;
pub(crate) const LINE_WIDTH: u32 = 2;

/// Where a left and a right curve are laid over each other, the left is
/// drawn wider underneath, so that a perfectly symmetric gait still
/// shows both.
pub(crate) fn overlay_width(side: gaitlog::Side) -> u32 {
    match side {
        gaitlog::Side::Left => 2 * LINE_WIDTH,
        gaitlog::Side::Right => LINE_WIDTH,
    }
}

/// The colour of a side's data.
pub fn side_colour(side: gaitlog::Side) -> RGBColor {
    match side {
        gaitlog::Side::Left => LEFT,
        gaitlog::Side::Right => RIGHT,
    }
}
