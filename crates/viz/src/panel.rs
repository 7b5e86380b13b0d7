//! One chart of a figure as plain data (lines, shaded bands, guide lines,
//! notes, ranges) and the one function that draws it on any plotters
//! backend.  Every figure is a grid of these, so PNG, SVG, the
//! side-by-side comparisons and the animation frames all draw through the
//! same code, and two gaits' panels can share ranges before drawing.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::font::FAMILY;
use crate::style::{BODY, CAPTION_SIZE, LABEL_SIZE, LINE_WIDTH};

/// Pixels kept for the axes' labels and the caption, and the margin.
const X_LABEL_AREA: u32 = 36;
const Y_LABEL_AREA: u32 = 58;
const MARGIN: u32 = 6;
const CAPTION_AREA: u32 = CAPTION_SIZE + 12;

#[derive(Debug, Clone)]
pub(crate) struct Line {
    pub points: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub width: u32,
    pub dashed: bool,
    pub dots: bool,
    pub label: Option<String>,
}

impl Line {
    pub fn new(points: Vec<(f64, f64)>, colour: RGBColor) -> Self {
        Self {
            points,
            colour,
            width: LINE_WIDTH,
            dashed: false,
            dots: false,
            label: None,
        }
    }

    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }

    pub fn dots(mut self) -> Self {
        self.dots = true;
        self
    }

    pub fn labelled(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
}

/// A shaded stretch of the x axis (a contact mode).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Band {
    pub from: f64,
    pub to: f64,
    pub colour: RGBColor,
}

/// A dashed line across the panel at `at` (x for vertical guides, y for
/// horizontal ones), with an optional label.
#[derive(Debug, Clone)]
pub(crate) struct Guide {
    pub at: f64,
    pub colour: RGBColor,
    pub label: Option<String>,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
    pub bands: Vec<Band>,
    pub vertical: Vec<Guide>,
    pub horizontal: Vec<Guide>,
    /// Lines of text in the top-left corner (a summary number).
    pub notes: Vec<String>,
    /// Ranges; `None` until [`Panel::fit`].
    pub x: Option<(f64, f64)>,
    pub y: Option<(f64, f64)>,
    /// One metre is as long across as up (stick figures).
    pub equal_aspect: bool,
}

fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |r, v| {
        Some(r.map_or((v, v), |(a, b): (f64, f64)| (a.min(v), b.max(v))))
    })
}

/// 5 % either side; a flat range opens around its value.
fn padded((a, b): (f64, f64)) -> (f64, f64) {
    let span = b - a;
    if span <= 1e-12 {
        let half = (a.abs() * 0.1).max(0.1);
        return (a - half, b + half);
    }
    (a - 0.05 * span, b + 0.05 * span)
}

pub(crate) fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, b) => a.or(b),
    }
}

impl Panel {
    pub fn new(title: impl Into<String>, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// The extent of the data along x.
    pub fn data_x(&self) -> Option<(f64, f64)> {
        extent(self.lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)))
    }

    /// The extent of the data and horizontal guides along y.
    pub fn data_y(&self) -> Option<(f64, f64)> {
        let lines = self.lines.iter().flat_map(|l| l.points.iter().map(|p| p.1));
        extent(lines.chain(self.horizontal.iter().map(|g| g.at)))
    }

    /// Ranges that hold the data, unless already set.
    pub fn fit(&mut self) {
        self.x = self.x.or_else(|| self.data_x().map(padded));
        self.y = self.y.or_else(|| self.data_y().map(padded));
    }
}

/// Widens one range so that a unit spans as many pixels along x as
/// along y in a plot of `w` x `h` pixels.
fn equalise(x: (f64, f64), y: (f64, f64), (w, h): (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (w.max(1) as f64, h.max(1) as f64);
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let around = |(a, b): (f64, f64), px: f64| {
        let (c, half) = ((a + b) / 2.0, per_px * px / 2.0);
        (c - half, c + half)
    };
    (around(x, w), around(y, h))
}

/// Draws `p` (fitted or not) filling `area`.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut x = p.x.or_else(|| p.data_x().map(padded)).unwrap_or((0.0, 1.0));
    let mut y = p.y.or_else(|| p.data_y().map(padded)).unwrap_or((0.0, 1.0));
    if p.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let plot = (
            w.saturating_sub(Y_LABEL_AREA + 2 * MARGIN),
            h.saturating_sub(X_LABEL_AREA + CAPTION_AREA + 2 * MARGIN),
        );
        (x, y) = equalise(x, y, plot);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FAMILY, CAPTION_SIZE))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FAMILY, LABEL_SIZE))
        .axis_desc_style((FAMILY, LABEL_SIZE))
        .x_labels(7)
        .y_labels(6)
        .max_light_lines(0)
        .bold_line_style(BLACK.mix(0.07))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(
            p.bands
                .iter()
                .map(|b| Rectangle::new([(b.from, y.0), (b.to, y.1)], b.colour.mix(0.10).filled())),
        )
        .map_err(err)?;
    // Vertical guides are labelled at their top, horizontal ones above
    // their middle (clear of the notes at the left and the legend at the
    // right).
    let top_left = Pos::new(HPos::Left, VPos::Top);
    let above = Pos::new(HPos::Center, VPos::Bottom);
    let guides = p
        .vertical
        .iter()
        .map(|g| (g, [(g.at, y.0), (g.at, y.1)], (g.at, y.1), top_left))
        .chain(p.horizontal.iter().map(|g| {
            let middle = ((x.0 + x.1) / 2.0, g.at);
            (g, [(x.0, g.at), (x.1, g.at)], middle, above)
        }));
    for (g, ends, label_at, pos) in guides {
        let style = g.colour.stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new(ends, 6, 4, style))
            .map_err(err)?;
        if let Some(text) = &g.label {
            let font = (FAMILY, LABEL_SIZE).into_font().color(&g.colour).pos(pos);
            chart
                .draw_series(std::iter::once(Text::new(text.clone(), label_at, font)))
                .map_err(err)?;
        }
    }
    for line in &p.lines {
        let style = line.colour.stroke_width(line.width);
        let points = line.points.iter().copied();
        let anno = if line.dashed {
            chart.draw_series(DashedLineSeries::new(points, 8, 5, style))
        } else {
            chart.draw_series(LineSeries::new(points, style))
        }
        .map_err(err)?;
        if let Some(label) = &line.label {
            let dashed = line.dashed;
            anno.label(label.clone()).legend(move |(lx, ly)| {
                let ends = vec![(lx, ly), (lx + 18, ly)];
                if dashed {
                    DashedPathElement::new(ends, 4, 3, style).into_dyn()
                } else {
                    PathElement::new(ends, style).into_dyn()
                }
            });
        }
        if line.dots {
            let dot = line.colour.filled();
            chart
                .draw_series(
                    line.points
                        .iter()
                        .map(|&q| Circle::new(q, line.width + 1, dot)),
                )
                .map_err(err)?;
        }
    }
    if p.lines.iter().any(|l| l.label.is_some()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font((FAMILY, LABEL_SIZE))
            .draw()
            .map_err(err)?;
    }
    let plot = chart.plotting_area().strip_coord_spec();
    for (i, note) in p.notes.iter().enumerate() {
        let font = (FAMILY, LABEL_SIZE).into_font().color(&BODY);
        let at = (8, 6 + i as i32 * (LABEL_SIZE as i32 + 5));
        plot.draw(&Text::new(note.clone(), at, font)).map_err(err)?;
    }
    Ok(())
}
