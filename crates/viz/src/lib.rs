//! Figures and animations of gaits (issue 4), drawn with plotters: PNG
//! and SVG figures of a plan or of two plans side by side, a planned
//! against simulated tracking figure, and animated stick figures (GIF) of
//! a plan or a run.  One public function per output; the `dircon` binary
//! decides where the files go.
//!
//! Input is a [`GaitSeries`] (the columns of `trajectory.csv`, built from
//! CSV text or vectors), its support intervals, and the [`Robot`] (the
//! planar model of the URDF) whose forward kinematics give the stick
//! figures and foot paths.  Text is drawn with a font shipped in the
//! crate, so no system font library is needed.

mod animate;
mod error;
mod figures;
mod font;
mod grid;
mod kinematics;
mod panel;
mod samples;
pub mod style;

use std::path::{Path, PathBuf};

pub use animate::{ANIMATION_SIZE, FRAME_MS};
pub use error::VizError;
pub use figures::Figure;
pub use gaitlog::{GaitSeries, Interval, Mode, Robot, Side};

use grid::{Grid, Layout};

/// When each foot is on the ground, as intervals of the cycle (the left
/// support of the three-mode gait wraps through the cycle's end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supports {
    pub left: Interval,
    pub right: Interval,
}

impl Supports {
    pub fn get(&self, side: Side) -> Interval {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
        }
    }

    /// The supports the series' contact modes give.
    pub fn from_modes(series: &GaitSeries) -> Result<Self, VizError> {
        let get = |side: Side| {
            series.support(side).ok_or_else(|| {
                VizError::input(format!(
                    "the series' modes give no single support interval of the {} foot",
                    side.name()
                ))
            })
        };
        Ok(Self {
            left: get(Side::Left)?,
            right: get(Side::Right)?,
        })
    }
}

/// One gait to draw: a label for titles, its samples and supports.
#[derive(Debug, Clone, Copy)]
pub struct Gait<'a> {
    pub label: &'a str,
    pub series: &'a GaitSeries,
    pub supports: Supports,
}

impl<'a> Gait<'a> {
    /// A gait whose supports come from its series' modes.
    pub fn new(label: &'a str, series: &'a GaitSeries) -> Result<Self, VizError> {
        Self::with_supports(label, series, Supports::from_modes(series)?)
    }

    /// A gait with supports given; they must lie within the cycle.
    pub fn with_supports(
        label: &'a str,
        series: &'a GaitSeries,
        supports: Supports,
    ) -> Result<Self, VizError> {
        for side in Side::BOTH {
            let i = supports.get(side);
            let inside = |t: f64| t.is_finite() && (-1e-9..=series.period + 1e-9).contains(&t);
            if !(inside(i.start) && inside(i.end) && i.duration(series.period) > 0.0) {
                return Err(VizError::input(format!(
                    "the {} support [{}, {}] s is not an interval of the {} s cycle",
                    side.name(),
                    i.start,
                    i.end,
                    series.period
                )));
            }
        }
        Ok(Self {
            label,
            series,
            supports,
        })
    }
}

/// The plan's bounds that the figures draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureOptions {
    /// Friction coefficient mu of the cone |fx| <= mu fz.
    pub friction: f64,
    /// The swing foot's height bound, m.
    pub swing_height_bound: f64,
}

impl Default for FigureOptions {
    /// The planner's defaults (`dircon` gait configuration).
    fn default() -> Self {
        Self {
            friction: 0.6,
            swing_height_bound: 0.10,
        }
    }
}

/// Writes one figure of one or more gaits side by side to
/// `out_dir/STEM.png` and `out_dir/STEM.svg` ([`Figure::stem`], at
/// [`Figure::size`]).  [`Figure::Tracking`] needs a run: see
/// [`write_tracking_figure`].
pub fn write_figure(
    figure: Figure,
    gaits: &[Gait],
    robot: &Robot,
    options: &FigureOptions,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, VizError> {
    if gaits.is_empty() {
        return Err(VizError::input("a figure needs at least one gait"));
    }
    let FigureOptions {
        friction,
        swing_height_bound: bound,
    } = *options;
    if !(friction.is_finite() && friction >= 0.0 && bound.is_finite() && bound > 0.0) {
        return Err(VizError::input(format!(
            "friction {friction} and swing height bound {bound} m must be finite, non-negative and positive"
        )));
    }
    let mut columns = Vec::new();
    for g in gaits {
        columns.push(match figure {
            Figure::Joints => figures::joints::columns(g)?,
            Figure::Symmetry => figures::symmetry::columns(g)?,
            Figure::Forces => figures::forces::columns(g, friction)?,
            Figure::Base => figures::base::columns(g)?,
            Figure::Swing => figures::swing::columns(g, robot, bound)?,
            Figure::KeyFrames => figures::keyframes::columns(g, robot)?,
            Figure::Tracking => {
                return Err(VizError::input(
                    "the tracking figure is drawn by write_tracking_figure",
                ));
            }
        });
    }
    let layout = if figure == Figure::KeyFrames {
        Layout::Rows
    } else {
        Layout::Columns
    };
    let size = figure.size(gaits.len() as u32);
    Grid::new(figure.title().to_string(), columns, layout, size).write(out_dir, figure.stem())
}

/// Every figure of a plan ([`Figure::PLAN`]) into `out_dir`, PNG and SVG.
pub fn write_plan_figures(
    gait: &Gait,
    robot: &Robot,
    options: &FigureOptions,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, VizError> {
    let mut out = Vec::new();
    for f in Figure::PLAN {
        out.extend(write_figure(
            f,
            std::slice::from_ref(gait),
            robot,
            options,
            out_dir,
        )?);
    }
    Ok(out)
}

/// Every figure of two gaits side by side (`dircon compare`: symmetric
/// and baseline), matching panels on the same scales.
pub fn write_compare_figures(
    gaits: [&Gait; 2],
    robot: &Robot,
    options: &FigureOptions,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, VizError> {
    let pair = [*gaits[0], *gaits[1]];
    let mut out = Vec::new();
    for f in Figure::PLAN {
        out.extend(write_figure(f, &pair, robot, options, out_dir)?);
    }
    Ok(out)
}

/// Planned against simulated joint positions (`out_dir/tracking.png` and
/// `.svg`): `run` has the plan's `J_q` columns, on a clock that starts
/// with the plan's cycle.
pub fn write_tracking_figure(
    plan: &GaitSeries,
    run: &GaitSeries,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, VizError> {
    let columns = figures::tracking::columns(plan, run)?;
    let f = Figure::Tracking;
    Grid::new(
        f.title().to_string(),
        vec![columns],
        Layout::Columns,
        f.size(1),
    )
    .write(out_dir, f.stem())
}

/// The most cycles an animation of a plan shows (each is about 20
/// frames).
pub const MAX_CYCLES: usize = 50;

/// The plan walked for `cycles` cycles as an animated GIF at `path`
/// ([`ANIMATION_SIZE`], a frame every [`FRAME_MS`] ms).
pub fn write_plan_animation(
    gait: &Gait,
    robot: &Robot,
    cycles: usize,
    path: &Path,
) -> Result<PathBuf, VizError> {
    if !(1..=MAX_CYCLES).contains(&cycles) {
        return Err(VizError::input(format!(
            "an animation shows 1 to {MAX_CYCLES} cycles, not {cycles}"
        )));
    }
    let stills = animate::plan_stills(gait, robot, cycles)?;
    animate::write_gif(robot, &stills, path)
}

/// A simulated run (a series with the plan's columns, as long as it
/// went) as an animated GIF at `path`; with `plan`, its planned pose is
/// drawn as a grey ghost behind the simulated one.
pub fn write_run_animation(
    label: &str,
    run: &GaitSeries,
    plan: Option<&GaitSeries>,
    robot: &Robot,
    path: &Path,
) -> Result<PathBuf, VizError> {
    let stills = animate::run_stills(label, run, plan, robot)?;
    animate::write_gif(robot, &stills, path)
}
